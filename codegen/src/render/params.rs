//! The parameter layout's file, `src/<robot>_params.rs`: the named blocks of the parameter vector.

use askama::Template;

use super::text::{doc_comment, escape_brackets};
use crate::tape::Index;

/// A block of a parameter layout, as `params.rs.jinja` prints it.
pub(crate) struct ParamBlockItem {
    pub(crate) name: String,
    pub(crate) const_name: String,
    pub(crate) doc: Vec<String>,
    start: usize,
    end: usize,
    slots: usize,
    stride: usize,
    /// `(doc lines, NAME, start, end)` within a record; empty for a plain block.
    pub(crate) fields: Vec<(Vec<String>, String, usize, usize)>,
}

/// The blocks of a parameter layout, as the templates print them.
pub(crate) fn param_blocks(layout: &crate::tape::ParamLayout) -> Vec<ParamBlockItem> {
    layout
        .blocks
        .iter()
        .map(|b| ParamBlockItem {
            name: b.name.clone(),
            const_name: b.name.to_uppercase(),
            doc: doc_comment(&escape_brackets(&b.doc)),
            start: b.offset,
            end: b.offset + b.len,
            slots: b.slots.unwrap_or(1),
            stride: b.stride.unwrap_or(b.len),
            fields: b
                .fields
                .iter()
                .flatten()
                .map(|f| {
                    (
                        doc_comment(&escape_brackets(&f.doc)),
                        f.name.to_uppercase(),
                        f.offset,
                        f.offset + f.len,
                    )
                })
                .collect(),
        })
        .collect()
}

#[derive(Template)]
#[template(path = "params.rs.jinja", escape = "none")]
struct ParamsFile<'a> {
    casadi_version: &'a str,
    robot: &'a str,
    len: usize,
    blocks: Vec<ParamBlockItem>,
}

/// Renders `src/<robot>_params.rs` (before rustfmt), the named layout of a robot's parameter vector.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn params_file(
    index: &Index,
    robot: &str,
    layout: &crate::tape::ParamLayout,
) -> Result<String, askama::Error> {
    let blocks = param_blocks(layout);
    ParamsFile {
        casadi_version: &index.casadi_version,
        robot,
        len: layout.len,
        blocks,
    }
    .render()
}
