//! The MJCF export against MuJoCo itself (where scripts/setup_mujoco.sh
//! made target/mujoco-venv; skipped, saying so, otherwise): MuJoCo loads
//! each built-in world's model, every piece is a geom of the same name, a
//! box's eight corners from MuJoCo's position, rotation and half sizes are
//! the piece's vertices, a mesh's vertices placed by MuJoCo are the
//! piece's, and the sphere has the scene's radius and friction.

use phd_demo::Placement;
use phd_sim::export::{mjcf, scene, MjcfOptions, SceneExport};
use phd_sim::{MisalignmentRange, Vec3};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn python() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/mujoco-venv/bin/python");
    p.is_file().then_some(p)
}

fn inspect(python: &Path, exported: &SceneExport) -> Value {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = dir.path().join("scene.xml");
    std::fs::write(&model, mjcf(exported, &MjcfOptions::default())).expect("write model");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("mujoco/inspect_model.py");
    let out = std::process::Command::new(python)
        .arg(script)
        .arg(&model)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "MuJoCo refused the model: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON from inspect_model.py")
}

fn vec3(v: &Value) -> Vec3 {
    let a: Vec<f64> = v
        .as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    Vec3::new(a[0], a[1], a[2])
}

/// Every point of `a` within `tol` of one of `b`, and the counts equal.
fn same_points(a: &[Vec3], b: &[Vec3], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter().all(|p| b.iter().any(|q| (p - q).norm() < tol))
        && b.iter().all(|p| a.iter().any(|q| (p - q).norm() < tol))
}

fn box_corners(geom: &Value) -> Vec<Vec3> {
    let pos = vec3(&geom["pos"]);
    let rot: Vec<Vec3> = geom["rot"]
        .as_array()
        .expect("rows")
        .iter()
        .map(vec3)
        .collect();
    let half = vec3(&geom["size"]);
    let mut out = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let local = Vec3::new(sx * half.x, sy * half.y, sz * half.z);
                out.push(
                    pos + Vec3::new(rot[0].dot(&local), rot[1].dot(&local), rot[2].dot(&local)),
                );
            }
        }
    }
    out
}

#[test]
fn mujoco_loads_the_exported_worlds_with_the_pieces_where_phd_sim_has_them() {
    let Some(python) = python() else {
        eprintln!("skipped: no target/mujoco-venv (run scripts/setup_mujoco.sh)");
        return;
    };
    for (name, _) in phd_sim::worlds::BUILTIN {
        let world = phd_sim::worlds::builtin(name).expect("world");
        let m = MisalignmentRange::of_world(&world).draw(1000);
        let exported = scene(&world, &m, &Placement::default());
        let model = inspect(&python, &exported);
        let geoms = model["geoms"].as_array().expect("geoms");
        let (mut boxes, mut meshes) = (0, 0);
        for piece in &exported.pieces {
            let geom = geoms
                .iter()
                .find(|g| g["name"] == piece.name.as_str())
                .unwrap_or_else(|| panic!("{name}: no geom {}", piece.name));
            let ours: Vec<Vec3> = piece
                .vertices_mm
                .iter()
                .map(|v| Vec3::from(*v) * 1e-3)
                .collect();
            match geom["type"].as_str() {
                Some("mjGEOM_BOX") => {
                    boxes += 1;
                    assert!(
                        same_points(&ours, &box_corners(geom), 1e-9),
                        "{name}: {geom}"
                    );
                }
                Some("mjGEOM_MESH") => {
                    meshes += 1;
                    let theirs: Vec<Vec3> = geom["vertices"]
                        .as_array()
                        .expect("vertices")
                        .iter()
                        .map(vec3)
                        .collect();
                    // MuJoCo keeps mesh vertices in single precision.
                    assert!(
                        same_points(&ours, &theirs, 1e-6),
                        "{name} {}: {theirs:?}",
                        piece.name
                    );
                }
                other => panic!("{name} {}: geom type {other:?}", piece.name),
            }
            let mu = geom["friction"][0].as_f64().expect("friction");
            assert!((mu - exported.friction).abs() < 1e-12);
        }
        let sphere = geoms
            .iter()
            .find(|g| g["name"] == "sphere")
            .expect("sphere");
        let r = sphere["size"][0].as_f64().expect("radius");
        assert!((r - exported.sphere_radius_mm * 1e-3).abs() < 1e-12);
        let start = vec3(&sphere["pos"]);
        assert!((start - Vec3::from(exported.start_mm) * 1e-3).norm() < 1e-12);
        eprintln!(
            "{name}: {boxes} boxes, {meshes} meshes, MuJoCo {}",
            model["mujoco"]
        );
        assert!(boxes + meshes == exported.pieces.len());
    }
}
