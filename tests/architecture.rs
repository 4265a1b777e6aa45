//! The import rule of docs/design.md ("Layers"), kept true, in the spirit of rust-analyzer's tidy tests: every
//! crate of the workspace is read with `syn`, each path it uses (`use` trees and paths in code) is resolved to
//! the file that defines the item, re-exports followed, and
//! - an import may not go up: a file of layer k uses only layers ≤ k (each crate's layers, ground first, are
//!   listed below; every top-level module must be in the list);
//! - no import cycle, anywhere: a module and its parts (child modules) are one unit, so a child may use its
//!   parent's items and the parent its children's; between siblings — the layers of a crate, the files of a
//!   layer, the parts of a module — the imports form no cycle (re-exports are followed to the file that
//!   defines the item, so a cycle through a parent's `pub use` is found). `#[cfg(test)]` modules are no part
//!   of that graph, but keep to their layer: a test that needs a layer above lives in that layer.
//!
//! A failure names the offending line (`file:line: path`), and for a cycle every line that closes it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

use syn::spanned::Spanned;
use syn::visit::Visit;

/// A crate to check: its root file, its layers (top-level modules, ground first; several on one level are
/// listed together) and the other workspace crates it may name, which lie below all its layers.
struct CrateSpec {
    root: &'static str,
    layers: &'static [&'static [&'static str]],
    /// Crate names (as written in paths) whose items count as the ground (`surfnav_core` for `surfnav`),
    /// or, for a binary, its own library (`surfnav`): paths into them are not edges of this crate.
    below: &'static [&'static str],
}

const CRATES: &[CrateSpec] = &[
    CrateSpec {
        root: "core/src/lib.rs",
        layers: &[&["surface"], &["control"]],
        below: &["surfnav_generated"],
    },
    CrateSpec {
        root: "src/lib.rs",
        layers: &[
            &["validate", "autodiff"],
            &["robot"],
            &["navigation"],
            &["plant"],
            &["scenario"],
            &["simulation"],
            &["sweep"],
            &["report"],
        ],
        below: &["surfnav_core", "surfnav_generated"],
    },
    CrateSpec {
        root: "src/main.rs",
        layers: &[&["cli"]],
        below: &["surfnav"],
    },
    CrateSpec {
        root: "codegen/src/lib.rs",
        layers: &[
            &["error"],
            &["op", "tape", "files", "rustfmt"],
            &["ir", "interp"],
            &["passes", "guards"],
            &["render"],
        ],
        below: &[],
    },
];

/// One module: its file, where it sits, and what it defines and imports.
#[derive(Debug, Default)]
struct Module {
    file: PathBuf,
    children: BTreeMap<String, usize>,
    parent: Option<usize>,
    /// Names defined here (structs, functions, ...).
    items: BTreeSet<String>,
    /// Names brought in by `use`, with the path they stand for.
    uses: BTreeMap<String, Vec<String>>,
    /// `use path::*` targets.
    globs: Vec<Vec<String>>,
    /// Every path this module's code names, with its line.
    paths: Vec<(usize, Vec<String>)>,
    /// A `#[cfg(test)]` module, or inside one.
    test: bool,
}

#[derive(Debug, Default)]
struct CrateModules {
    modules: Vec<Module>,
}

/// Collects one file's (and its inline modules') items, uses and paths.
struct Collector<'a> {
    crate_modules: &'a mut CrateModules,
    current: usize,
    dir_for_children: PathBuf,
    pending_files: Vec<(usize, PathBuf)>,
}

fn path_segments(path: &syn::Path) -> Vec<String> {
    path.segments.iter().map(|s| s.ident.to_string()).collect()
}

impl Collector<'_> {
    fn module(&mut self) -> &mut Module {
        &mut self.crate_modules.modules[self.current]
    }

    fn use_tree(&mut self, tree: &syn::UseTree, prefix: &mut Vec<String>, line: usize) {
        match tree {
            syn::UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                self.use_tree(&p.tree, prefix, line);
                prefix.pop();
            }
            syn::UseTree::Name(n) => {
                let name = n.ident.to_string();
                let mut full = prefix.clone();
                if name != "self" {
                    full.push(name.clone());
                }
                let key = if name == "self" {
                    prefix.last().cloned().unwrap_or_default()
                } else {
                    name
                };
                self.module().uses.insert(key, full.clone());
                self.module().paths.push((line, full));
            }
            syn::UseTree::Rename(r) => {
                let mut full = prefix.clone();
                if r.ident != "self" {
                    full.push(r.ident.to_string());
                }
                self.module()
                    .uses
                    .insert(r.rename.to_string(), full.clone());
                self.module().paths.push((line, full));
            }
            syn::UseTree::Glob(_) => {
                self.module().globs.push(prefix.clone());
                self.module().paths.push((line, prefix.clone()));
            }
            syn::UseTree::Group(g) => {
                for t in &g.items {
                    self.use_tree(t, prefix, line);
                }
            }
        }
    }
}

/// `#[cfg(test)]`.
fn is_cfg_test(attr: &syn::Attribute) -> bool {
    attr.path().is_ident("cfg")
        && attr
            .parse_args::<syn::Ident>()
            .is_ok_and(|ident| ident == "test")
}

impl<'ast> Visit<'ast> for Collector<'_> {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        let name = match item {
            syn::Item::Const(i) => Some(&i.ident),
            syn::Item::Enum(i) => Some(&i.ident),
            syn::Item::Fn(i) => Some(&i.sig.ident),
            syn::Item::Static(i) => Some(&i.ident),
            syn::Item::Struct(i) => Some(&i.ident),
            syn::Item::Trait(i) => Some(&i.ident),
            syn::Item::Type(i) => Some(&i.ident),
            syn::Item::Union(i) => Some(&i.ident),
            syn::Item::Macro(i) => i.ident.as_ref(),
            _ => None,
        };
        if let Some(name) = name {
            self.module().items.insert(name.to_string());
        }
        match item {
            syn::Item::Use(u) => {
                let line = u.span().start().line;
                self.use_tree(&u.tree, &mut Vec::new(), line);
            }
            syn::Item::Mod(m) => {
                let name = m.ident.to_string();
                let index = self.crate_modules.modules.len();
                let test = self.module().test || m.attrs.iter().any(is_cfg_test);
                let child = Module {
                    file: self.module().file.clone(),
                    parent: Some(self.current),
                    test,
                    ..Module::default()
                };
                self.crate_modules.modules.push(child);
                self.module().children.insert(name.clone(), index);
                let child_dir = self.dir_for_children.join(&name);
                match &m.content {
                    Some((_, items)) => {
                        let (saved, saved_dir) = (self.current, self.dir_for_children.clone());
                        self.current = index;
                        self.dir_for_children = child_dir;
                        for i in items {
                            self.visit_item(i);
                        }
                        self.current = saved;
                        self.dir_for_children = saved_dir;
                    }
                    None => {
                        let flat = self.dir_for_children.join(format!("{name}.rs"));
                        let nested = child_dir.join("mod.rs");
                        let file = if flat.exists() { flat } else { nested };
                        self.pending_files.push((index, file));
                    }
                }
            }
            _ => syn::visit::visit_item(self, item),
        }
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let line = path.span().start().line;
        let segments = path_segments(path);
        if segments.len() > 1 {
            self.module().paths.push((line, segments));
        }
        syn::visit::visit_path(self, path);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        // Paths inside macro calls (`matches!(x, crate::a::B)`, `format!`): read the tokens as expressions
        // where they parse, so that a path hidden in a macro is not missed.
        if let Ok(args) = mac.parse_body_with(
            syn::punctuated::Punctuated::<syn::Expr, syn::Token![,]>::parse_terminated,
        ) {
            for expr in &args {
                self.visit_expr(expr);
            }
        }
        syn::visit::visit_macro(self, mac);
    }
}

fn read_crate(root: &Path) -> CrateModules {
    let mut modules = CrateModules::default();
    modules.modules.push(Module {
        file: root.to_path_buf(),
        ..Module::default()
    });
    let mut queue = vec![(0usize, root.to_path_buf())];
    while let Some((index, file)) = queue.pop() {
        let text = fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let ast = syn::parse_file(&text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        modules.modules[index].file = file.clone();
        // A non-mod file `a/b.rs` keeps its children in `a/b/`; `mod.rs`, `lib.rs`, `main.rs` in their folder.
        let stem = file
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        let child_dir = if matches!(stem, "mod" | "lib" | "main") || index == 0 {
            file.parent().unwrap().to_path_buf()
        } else {
            file.with_extension("")
        };
        let mut collector = Collector {
            crate_modules: &mut modules,
            current: index,
            dir_for_children: child_dir,
            pending_files: Vec::new(),
        };
        for item in &ast.items {
            collector.visit_item(item);
        }
        queue.extend(collector.pending_files);
    }
    modules
}

/// Where a path leads: the module whose file defines its item (re-exports and globs followed).
fn resolve(
    crate_modules: &CrateModules,
    from: usize,
    path: &[String],
    below: &[&str],
    depth: usize,
) -> Option<usize> {
    if depth > 32 || path.is_empty() {
        return None;
    }
    let modules = &crate_modules.modules;
    let (mut at, rest) = match path[0].as_str() {
        "crate" => (0, &path[1..]),
        "self" => (from, &path[1..]),
        "super" => {
            let mut at = from;
            let mut rest = path;
            while rest.first().is_some_and(|s| s == "super") {
                at = modules[at].parent?;
                rest = &rest[1..];
            }
            (at, rest)
        }
        first if below.contains(&first) => return None,
        first => {
            // A name in scope: a child module, or something this module's `use` brought in.
            let module = &modules[from];
            if let Some(&child) = module.children.get(first) {
                (child, &path[1..])
            } else if let Some(target) = module.uses.get(first) {
                if target.as_slice() == path {
                    return None;
                }
                let mut full = target.clone();
                full.extend_from_slice(&path[1..]);
                return resolve(crate_modules, from, &full, below, depth + 1);
            } else {
                return None;
            }
        }
    };
    for (k, segment) in rest.iter().enumerate() {
        let module = &modules[at];
        if let Some(&child) = module.children.get(segment) {
            at = child;
            continue;
        }
        if module.items.contains(segment) {
            return Some(at);
        }
        if let Some(target) = module.uses.get(segment) {
            let mut full = target.clone();
            full.extend_from_slice(&rest[k + 1..]);
            return resolve(crate_modules, at, &full, below, depth + 1).or(Some(at));
        }
        for glob in &module.globs {
            let mut full = glob.clone();
            full.extend_from_slice(&rest[k..]);
            if let Some(found) = resolve(crate_modules, at, &full, below, depth + 1) {
                return Some(found);
            }
        }
        return Some(at);
    }
    Some(at)
}

/// `m` and its ancestors, from the crate root down.
fn chain(crate_modules: &CrateModules, mut m: usize) -> Vec<usize> {
    let mut chain = vec![m];
    while let Some(p) = crate_modules.modules[m].parent {
        chain.push(p);
        m = p;
    }
    chain.reverse();
    chain
}

/// The two children of the lowest common ancestor of `a` and `b` under which they lie, with that ancestor;
/// `None` if one contains the other (a module and its parts are one unit).
fn sibling_pair(crate_modules: &CrateModules, a: usize, b: usize) -> Option<(usize, usize, usize)> {
    let (ca, cb) = (chain(crate_modules, a), chain(crate_modules, b));
    let common = ca.iter().zip(&cb).take_while(|(x, y)| x == y).count();
    (common < ca.len() && common < cb.len()).then(|| (ca[common - 1], ca[common], cb[common]))
}

fn relative(root: &Path, file: &Path) -> String {
    file.strip_prefix(root)
        .unwrap_or(file)
        .display()
        .to_string()
}

/// Edges between sibling modules, by their parent: (from child, to child) → the first line that makes it.
type Edges = BTreeMap<usize, BTreeMap<(usize, usize), String>>;

fn check_crate(workspace: &Path, spec: &CrateSpec, problems: &mut Vec<String>) {
    let root = workspace.join(spec.root);
    let crate_modules = read_crate(&root);
    let modules = &crate_modules.modules;
    let name_of = |m: usize| {
        let parent = &modules[modules[m].parent.expect("not the root")];
        parent
            .children
            .iter()
            .find(|(_, i)| **i == m)
            .map(|(n, _)| n.clone())
            .unwrap_or_default()
    };
    let level_of = |name: &str| spec.layers.iter().position(|level| level.contains(&name));
    for name in modules[0].children.keys() {
        if level_of(name).is_none() {
            problems.push(format!(
                "{}: module `{name}` is in no layer of tests/architecture.rs (place it, and in docs/design.md)",
                spec.root
            ));
        }
    }
    let mut edges = Edges::new();
    for (index, module) in modules.iter().enumerate() {
        for (line, path) in &module.paths {
            let Some(target) = resolve(&crate_modules, index, path, spec.below, 0) else {
                continue;
            };
            let Some((parent, from, to)) = sibling_pair(&crate_modules, index, target) else {
                continue;
            };
            let witness = format!(
                "{}:{line}: `{}`",
                relative(workspace, &module.file),
                path.join("::")
            );
            if parent == 0
                && let (Some(a), Some(b)) = (level_of(&name_of(from)), level_of(&name_of(to)))
                && b > a
            {
                problems.push(format!(
                    "{witness} goes up a layer, from `{}` to `{}`",
                    name_of(from),
                    name_of(to)
                ));
            }
            // Tests are no part of the import graph (as cargo lets dev-dependencies point anywhere), but
            // they stay in their layer: a test that needs a layer above belongs to that layer.
            if !module.test {
                edges
                    .entry(parent)
                    .or_default()
                    .entry((from, to))
                    .or_insert(witness);
            }
        }
    }
    for siblings in edges.values() {
        for cycle in cycles(siblings) {
            let mut message = String::from("import cycle:");
            for pair in cycle.windows(2) {
                let witness = &siblings[&(pair[0], pair[1])];
                let to = relative(workspace, &modules[pair[1]].file);
                message.push_str(&format!("\n    {witness} → {to}"));
            }
            problems.push(message);
        }
    }
}

/// One cycle through each strongly connected part of a graph of sibling modules, as the list of its nodes
/// with the first repeated at the end.
fn cycles<T>(edges: &BTreeMap<(usize, usize), T>) -> Vec<Vec<usize>> {
    let mut next: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &(a, b) in edges.keys() {
        next.entry(a).or_default().push(b);
    }
    let mut found = Vec::new();
    let mut covered = BTreeSet::new();
    for &start in next.keys() {
        if covered.contains(&start) {
            continue;
        }
        // Breadth first, for the shortest way back to `start`.
        let mut previous: BTreeMap<usize, usize> = BTreeMap::new();
        let mut frontier = vec![start];
        let mut closed = None;
        'search: while !frontier.is_empty() {
            let mut following = Vec::new();
            for node in frontier {
                for &to in next.get(&node).map(Vec::as_slice).unwrap_or(&[]) {
                    if to == start {
                        closed = Some(node);
                        break 'search;
                    }
                    if let std::collections::btree_map::Entry::Vacant(e) = previous.entry(to) {
                        e.insert(node);
                        following.push(to);
                    }
                }
            }
            frontier = following;
        }
        if let Some(last) = closed {
            // previous[] leads from `last` back to `start`: start → … → last → start.
            let mut cycle = vec![last];
            let mut node = last;
            while node != start {
                node = previous[&node];
                cycle.push(node);
            }
            cycle.reverse();
            cycle.push(start);
            covered.extend(cycle.iter().copied());
            found.push(cycle);
        }
    }
    found
}

#[test]
fn imports_go_down_the_layers_and_close_no_cycle() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut problems = Vec::new();
    for spec in CRATES {
        check_crate(workspace, spec, &mut problems);
    }
    assert!(
        problems.is_empty(),
        "{} import problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The checker itself finds what it is for: a small crate with an upward import and a cycle between two
/// files of one layer (through the layer's re-export), and one whose layers are kept.
#[test]
fn the_check_finds_an_upward_import_and_a_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    };
    write("src/lib.rs", "pub mod low;\npub mod high;\n");
    write(
        "src/low/mod.rs",
        "mod a;\nmod b;\npub use a::A;\npub use b::B;\n",
    );
    write(
        "src/low/a.rs",
        "use crate::low::B;\npub struct A(B);\npub fn f() -> crate::high::H { todo!() }\n",
    );
    write(
        "src/low/b.rs",
        "pub struct B;\nimpl B { fn g(_: super::A) {} }\n",
    );
    write("src/high/mod.rs", "use crate::low::A;\npub struct H(A);\n");
    let spec = CrateSpec {
        root: "src/lib.rs",
        layers: &[&["low"], &["high"]],
        below: &[],
    };
    let mut problems = Vec::new();
    check_crate(dir.path(), &spec, &mut problems);
    // The upward import, the cycle it closes with high's use of A, and the cycle of a and b.
    assert_eq!(problems.len(), 3, "{problems:#?}");
    assert_eq!(
        problems[0],
        "src/low/a.rs:3: `crate::high::H` goes up a layer, from `low` to `high`"
    );
    let within = problems
        .iter()
        .find(|p| p.contains("src/low/b.rs:2"))
        .expect("the cycle of a and b");
    assert!(
        within.contains("src/low/b.rs:2: `super::A` → src/low/a.rs"),
        "{within}"
    );
    assert!(
        within.contains("src/low/a.rs:1: `crate::low::B` → src/low/b.rs"),
        "{within}"
    );

    write("src/low/a.rs", "pub struct A(pub super::b::B);\n");
    write("src/low/b.rs", "pub struct B;\n");
    let mut problems = Vec::new();
    check_crate(dir.path(), &spec, &mut problems);
    assert!(problems.is_empty(), "{problems:#?}");
}
