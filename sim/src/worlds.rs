//! The example worlds, embedded so the `phd` binary works from any
//! directory: `obstacles2d`, `obstacles2d_varied`, `obstacles3d`, `corner`,
//! `lid_on_box`.

use crate::error::WorldError;
use crate::world::World;

/// Names and TOML text of the built-in worlds.
pub const BUILTIN: [(&str, &str); 5] = [
    (
        "obstacles2d",
        include_str!("../../examples/worlds/obstacles2d.toml"),
    ),
    (
        "obstacles2d_varied",
        include_str!("../../examples/worlds/obstacles2d_varied.toml"),
    ),
    (
        "obstacles3d",
        include_str!("../../examples/worlds/obstacles3d.toml"),
    ),
    ("corner", include_str!("../../examples/worlds/corner.toml")),
    (
        "lid_on_box",
        include_str!("../../examples/worlds/lid_on_box.toml"),
    ),
];

/// A built-in world by name.
pub fn builtin(name: &str) -> Result<World, WorldError> {
    let (_, text) =
        BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| WorldError::UnknownBuiltin {
                name: name.to_string(),
                builtin: BUILTIN.iter().map(|(n, _)| *n).collect(),
            })?;
    World::from_toml_str(text, &format!("examples/worlds/{name}.toml"))
}

/// The TOML text of a built-in world.
pub fn builtin_text(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// A world from a TOML file's text or, when `name_or_path` is not a file
/// (`read` returns None), a built-in world by name. Returns the world and
/// its TOML text.
pub fn resolve(
    name_or_path: &str,
    read: impl FnOnce(&str) -> Option<std::io::Result<String>>,
) -> Result<(World, String), WorldError> {
    match read(name_or_path) {
        Some(Ok(text)) => Ok((World::from_toml_str(&text, name_or_path)?, text)),
        Some(Err(e)) => Err(WorldError::Unreadable {
            file: name_or_path.to_string(),
            message: e.to_string(),
        }),
        None => {
            let world = builtin(name_or_path)?;
            Ok((
                world,
                builtin_text(name_or_path).unwrap_or_default().to_string(),
            ))
        }
    }
}
