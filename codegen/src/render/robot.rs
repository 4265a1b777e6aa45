//! The robot-generic half of the generated crate: `src/traits.rs` (the traits and their output types, the
//! parameter layout's names from the model) and one `src/<robot>_robot.rs` per robot with a parameter
//! layout (its unit type implementing them on its flat functions).

use askama::Template;

use super::params::{ParamBlockItem, param_blocks};
use super::text::output_struct_name;
use crate::tape::{Index, Robot};

/// The functions of `GeneratedDynamics`, without the `<robot>_` prefix: a robot with all of them gets a
/// unit type.
pub const DYNAMICS_FUNCTIONS: [&str; 8] = [
    "dynamics_set",
    "fk",
    "jacobian",
    "inertia",
    "coriolis",
    "gravity",
    "inverse_dynamics",
    "frames",
];

/// The further functions of `ControlFunctions` and `GeneratedRobot`: with them and a parameter layout, the
/// unit type implements those too.
pub const NAVIGATION_FUNCTIONS: [&str; 6] = [
    "belt_distance",
    "nav_approach",
    "nav_surface",
    "nav_tracking",
    "nav_tracking_hessian",
    "nav_factors",
];

#[derive(Template)]
#[template(path = "traits.rs.jinja", escape = "none")]
struct TraitsFile<'a> {
    casadi_version: &'a str,
    blocks: Vec<ParamBlockItem>,
    /// The largest `<ROBOT>_FORCE_PROFILE_CAPACITY` of the robots.
    force_profile_capacity: u64,
}

#[derive(Template)]
#[template(path = "robot.rs.jinja", escape = "none")]
struct RobotFile<'a> {
    casadi_version: &'a str,
    name: &'a str,
    ty: String,
    file: &'a str,
    nq: u64,
    np: usize,
    hash_name: String,
    /// Whether the robot has navigation functions and a layout (the traits beyond `GeneratedDynamics`).
    navigation: bool,
    /// The output struct of `<robot>_dynamics_set`.
    dynamics_output: String,
    links: Vec<String>,
    blocks: Vec<ParamBlockItem>,
}

/// Whether `robot` has every function of `functions`.
fn has_all(robot: &Robot, functions: &[&str]) -> bool {
    functions
        .iter()
        .all(|f| robot.functions.contains(&format!("{}_{f}", robot.name)))
}

/// The robots that get a unit type: those with a joint count and every function of [`DYNAMICS_FUNCTIONS`]
/// (a partial robot, such as a test fixture's, keeps its flat functions only).
pub fn typed_robots(index: &Index) -> impl Iterator<Item = &Robot> {
    index
        .robots
        .iter()
        .filter(|r| nq(r).is_ok() && has_all(r, &DYNAMICS_FUNCTIONS))
}

/// Whether a typed robot also implements the navigation traits: a parameter layout and every function of
/// [`NAVIGATION_FUNCTIONS`].
fn navigates(robot: &Robot) -> bool {
    robot.params.is_some() && has_all(robot, &NAVIGATION_FUNCTIONS)
}

/// The typed robots that implement `GeneratedRobot` too.
pub fn generic_robots(index: &Index) -> impl Iterator<Item = &Robot> {
    typed_robots(index).filter(|r| navigates(r))
}

/// `Puma560` for `puma560`, `Ur5` for `ur5`.
#[must_use]
pub fn type_name(robot: &str) -> String {
    let name = output_struct_name(robot);
    name.trim_end_matches("Output").to_owned()
}

/// Whether the robots of [`generic_robots`] share one parameter layout's names (the traits name them
/// once); the first that does not, as one line.
///
/// # Errors
///
/// The message naming the robot.
pub fn check(index: &Index) -> Result<(), String> {
    let mut first: Option<(&str, Vec<String>)> = None;
    for robot in generic_robots(index) {
        let names: Vec<String> = robot
            .params
            .iter()
            .flat_map(|p| &p.blocks)
            .map(block_signature)
            .collect();
        match &first {
            None => first = Some((&robot.name, names)),
            Some((other, expected)) if *expected != names => {
                return Err(format!(
                    "robot `{}`'s parameter layout has other blocks than robot `{other}`'s: the model script must \
                     define the same blocks for every robot",
                    robot.name
                ));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// A block's name with its record fields' names: what the traits' names depend on.
fn block_signature(b: &crate::tape::ParamBlock) -> String {
    let fields: Vec<&str> = b.fields.iter().flatten().map(|f| f.name.as_str()).collect();
    format!("{}({})", b.name, fields.join(","))
}

/// The robot's `<ROBOT>_NQ` constant.
fn nq(robot: &Robot) -> Result<u64, String> {
    let name = format!("{}_NQ", robot.name.to_uppercase());
    robot
        .constants
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.value)
        .ok_or_else(|| format!("robot `{}` has no constant `{name}`", robot.name))
}

/// Renders `src/traits.rs` (before rustfmt), or `None` when no robot has a unit type.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn traits_file(index: &Index) -> Option<Result<String, askama::Error>> {
    typed_robots(index).next()?;
    let blocks = generic_robots(index)
        .next()
        .and_then(|r| r.params.as_ref())
        .map(param_blocks)
        .unwrap_or_default();
    Some(
        TraitsFile {
            casadi_version: &index.casadi_version,
            blocks,
            force_profile_capacity: typed_robots(index)
                .filter_map(|r| {
                    let name = format!("{}_FORCE_PROFILE_CAPACITY", r.name.to_uppercase());
                    r.constants.iter().find(|c| c.name == name).map(|c| c.value)
                })
                .max()
                .unwrap_or(0),
        }
        .render(),
    )
}

/// Renders `src/<robot>_robot.rs` (before rustfmt) of a robot of [`typed_robots`], or `None` for a robot
/// without a joint count.
///
/// # Errors
///
/// A template error, which would be a bug of the template.
pub fn robot_file(index: &Index, robot: &Robot) -> Option<Result<String, askama::Error>> {
    let nq = nq(robot).ok()?;
    let navigation = navigates(robot);
    let layout = robot.params.as_ref().filter(|_| navigation);
    Some(
        RobotFile {
            casadi_version: &index.casadi_version,
            name: &robot.name,
            ty: type_name(&robot.name),
            file: &robot.file,
            nq,
            np: layout.map_or(0, |l| l.len),
            hash_name: format!("{}_ROBOT_FILE_FNV1A64", robot.name.to_uppercase()),
            navigation,
            dynamics_output: output_struct_name(&format!("{}_dynamics_set", robot.name)),
            links: (1..=nq).map(|i| format!("t{i}")).collect(),
            blocks: layout.map(param_blocks).unwrap_or_default(),
        }
        .render(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tape::{Constant, ParamBlock, ParamLayout};

    /// A robot with every trait function, `NQ` and one plain block named `block`.
    fn robot(name: &str, block: &str, all_functions: bool) -> Robot {
        let mut functions: Vec<String> = DYNAMICS_FUNCTIONS
            .iter()
            .chain(&NAVIGATION_FUNCTIONS)
            .map(|f| format!("{name}_{f}"))
            .collect();
        if !all_functions {
            functions.retain(|f| !f.ends_with("_frames"));
        }
        Robot {
            name: name.to_owned(),
            file: format!("codegen/robots/{name}.toml"),
            file_fnv1a64: 1,
            constants: vec![Constant {
                name: format!("{}_NQ", name.to_uppercase()),
                value: 6,
                doc: String::new(),
            }],
            functions,
            params: Some(ParamLayout {
                len: 1,
                blocks: vec![ParamBlock {
                    name: block.to_owned(),
                    offset: 0,
                    len: 1,
                    doc: String::new(),
                    slots: None,
                    stride: None,
                    fields: None,
                }],
            }),
        }
    }

    fn index(robots: Vec<Robot>) -> Index {
        Index {
            casadi_version: "3.8.2".to_owned(),
            model_constants: Vec::new(),
            robots,
        }
    }

    #[test]
    fn a_robot_without_every_function_keeps_its_flat_functions_only() {
        let mut dynamics_only = robot("dyn", "delta", true);
        dynamics_only.params = None;
        dynamics_only
            .functions
            .retain(|f| !f.contains("nav_") && !f.contains("belt"));
        let index = index(vec![
            robot("arm", "delta", true),
            robot("toy", "delta", false),
            dynamics_only,
        ]);
        let names: Vec<&str> = generic_robots(&index).map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["arm"]);
        let typed: Vec<&str> = typed_robots(&index).map(|r| r.name.as_str()).collect();
        assert_eq!(typed, ["arm", "dyn"]);
        assert_eq!(type_name("ur5"), "Ur5");
        assert_eq!(type_name("puma560"), "Puma560");
    }

    #[test]
    fn robots_whose_layouts_name_other_blocks_are_refused_naming_the_second() {
        let same = index(vec![robot("a", "delta", true), robot("b", "delta", true)]);
        assert_eq!(check(&same), Ok(()));
        let other = index(vec![robot("a", "delta", true), robot("b", "gamma", true)]);
        let message = check(&other).unwrap_err();
        assert!(
            message.starts_with("robot `b`'s parameter layout has other blocks than robot `a`'s"),
            "{message}"
        );
        assert!(!message.contains('\n'));
    }
}
