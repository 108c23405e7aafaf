//! The robot model a script names (`robot rv_m1`), found as a user would
//! hand it to `phd check --robot`: a URDF beside the script whose `<robot
//! name>` is the script's robot (compared as the checker compares them),
//! else one of the models shipped with phd (targets/robots/). The server
//! checks reach and joint speeds against it while the script is edited.

use phd_compiler::check::robot::same_robot;
use std::path::Path;

/// A URDF and the name messages give it.
#[derive(Debug, Clone)]
pub struct Model {
    pub urdf: String,
    pub origin: String,
}

/// The URDFs shipped with phd, under the names their files have.
const SHIPPED: &[(&str, &str)] = &[
    (
        "rv_m1.urdf",
        include_str!("../../targets/robots/rv_m1.urdf"),
    ),
    (
        "movemaster_rv_m2.urdf",
        include_str!("../../targets/robots/movemaster_rv_m2.urdf"),
    ),
    (
        "ur5_robot.urdf",
        include_str!("../../targets/robots/ur5_robot.urdf"),
    ),
    (
        "kuka_iiwa_pybullet.urdf",
        include_str!("../../targets/robots/kuka_iiwa_pybullet.urdf"),
    ),
    (
        "franka_panda_pybullet.urdf",
        include_str!("../../targets/robots/franka_panda_pybullet.urdf"),
    ),
];

/// Larger files are not read while typing (the URDF reader's own limit).
const MAX_URDF_BYTES: u64 = 16 << 20;

/// The `name` attribute of the first `<robot` element.
pub fn robot_name(urdf: &str) -> Option<&str> {
    let at = urdf.find("<robot")?;
    let tag = &urdf[at..at + urdf[at..].find('>')?];
    let value = tag.split("name=").nth(1)?;
    let quote = value.chars().next()?;
    value[1..].split(quote).next()
}

/// The model for robot `name` of the script at `uri` (a `file:` URI).
pub fn find(uri: &str, name: &str) -> Option<Model> {
    beside(uri, name).or_else(|| {
        SHIPPED
            .iter()
            .find(|(_, urdf)| robot_name(urdf).is_some_and(|n| same_robot(n, name)))
            .map(|(file, urdf)| Model {
                urdf: (*urdf).to_string(),
                origin: (*file).to_string(),
            })
    })
}

fn beside(uri: &str, name: &str) -> Option<Model> {
    let path = Path::new(uri.strip_prefix("file://")?);
    let mut entries: Vec<_> = std::fs::read_dir(path.parent()?)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    entries.sort();
    entries.into_iter().find_map(|p| {
        let small = std::fs::metadata(&p).ok()?.len() <= MAX_URDF_BYTES;
        let urdf = std::fs::read_to_string(&p).ok().filter(|_| small)?;
        robot_name(&urdf)
            .is_some_and(|n| same_robot(n, name))
            .then(|| Model {
                origin: p.display().to_string(),
                urdf,
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_model_is_found_by_its_name() {
        for (file, urdf) in SHIPPED {
            let name = robot_name(urdf).expect("a robot name");
            assert_eq!(
                find("untitled:x", name).map(|m| m.origin).as_deref(),
                Some(*file)
            );
        }
        assert_eq!(robot_name("<robot name='a b' x=\"1\">"), Some("a b"));
        assert!(find("untitled:x", "no_such_robot").is_none());
    }
}
