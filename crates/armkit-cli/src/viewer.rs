//! The offline 3D viewer: one self-contained HTML file (three.js r149 embedded, no network) that
//! plays a robot's joint-space motion. All kinematics happens here in Rust; the page only places
//! rigid bodies at precomputed world poses.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::{Geometry, Shape};
use armkit::spatial::Se3;
use armkit::trajectory::{interpolate_waypoints, resample_linear};
use armkit::{Data, Model};
use armkit_collision::{Scene, ShapeKind, TriangleMesh};
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;
use serde_json::Value;

use crate::output::write_atomic;

static TEMPLATE: &str = include_str!("../assets/viewer.html");
static VIEWER_JS: &str = include_str!("../assets/viewer.js");
/// three.js r149, the last release with a classic-script build (MIT, `assets/LICENSE_THREE`).
static THREE_JS: &str = include_str!("../assets/three-0.149.0.min.js");

/// Triangle budget per mesh; larger meshes are decimated by vertex clustering.
pub const MAX_MESH_TRIANGLES: usize = 20_000;

const ROBOT_COLORS: [&str; 2] = ["#d9dde3", "#4a78b5"];
const SCENE_COLOR: &str = "#e8913a";

/// A shape as the page draws it, in its body's frame (cylinders and capsules along z).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ViewShape {
    /// Box with full side lengths \[m\].
    Box {
        /// Side lengths \[m\].
        size: [f64; 3],
    },
    /// Cylinder centred on the origin.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Length \[m\].
        length: f64,
    },
    /// Capsule centred on the origin; `length` excludes the caps.
    Capsule {
        /// Radius \[m\].
        radius: f64,
        /// Length of the cylindrical part \[m\].
        length: f64,
    },
    /// Sphere centred on the origin.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// Triangle mesh, already scaled.
    Mesh {
        /// `x, y, z` per vertex \[m\].
        vertices: Vec<f64>,
        /// Three vertex indices per triangle.
        indices: Vec<u32>,
    },
}

/// One drawn element with its pose in its body's frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewItem {
    /// Name (scene object or link).
    pub name: String,
    /// The shape.
    pub shape: ViewShape,
    /// Position in the body frame \[m\].
    pub position: [f64; 3],
    /// Orientation in the body frame, `[w, x, y, z]`.
    pub quaternion_wxyz: [f64; 4],
    /// CSS colour.
    pub color: String,
    /// 1 = opaque.
    pub opacity: f64,
}

/// A rigid body: the fixed base or the body carried by one joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewBody {
    /// Joint name (or `base`).
    pub name: String,
    /// Its elements.
    pub items: Vec<ViewItem>,
}

/// A polyline in the world frame (e.g. the tool path).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Polyline {
    /// Legend name.
    pub name: String,
    /// CSS colour.
    pub color: String,
    /// `x, y, z` per point \[m\].
    pub points: Vec<f64>,
}

/// Everything the page shows; serialised as the JSON blob embedded in the HTML.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewerData {
    /// Page title.
    pub title: String,
    /// Where the robot geometry came from: `visual`, `collision` or `dh` (drawn from the
    /// kinematic chain).
    pub geometry: String,
    /// Warnings shown on the page (e.g. meshes that could not be loaded).
    pub notes: Vec<String>,
    /// Body 0 is the fixed base; body `i + 1` moves with joint `i`.
    pub bodies: Vec<ViewBody>,
    /// Time between displayed frames \[s\].
    pub dt: f64,
    /// Per displayed frame: `[x, y, z, qw, qx, qy, qz]` of each joint body in the world,
    /// concatenated in joint order.
    pub poses: Vec<Vec<f64>>,
    /// Static scene objects in the world frame.
    pub scene: Vec<ViewItem>,
    /// World-frame polylines.
    pub paths: Vec<Polyline>,
}

impl ViewerData {
    /// The viewer for `model` moving through `frames` (one configuration per displayed frame,
    /// `dt` seconds apart), with the tip-frame path as a polyline. Robot geometry: the visual
    /// elements, else the collision elements, else cylinders and capsules along the chain.
    pub fn new(model: &Model, frames: &[Vec<f64>], dt: f64) -> Result<Self> {
        ensure!(
            !frames.is_empty(),
            "the viewer needs at least one configuration"
        );
        ensure!(dt > 0.0 && dt.is_finite(), "frame time must be positive");
        let mut data = Data::new(model);
        let mut poses = Vec::with_capacity(frames.len());
        let mut tool = Vec::with_capacity(frames.len() * 3);
        for (k, q) in frames.iter().enumerate() {
            forward_kinematics(model, &mut data, q)
                .with_context(|| format!("configuration {k}"))?;
            let mut row = Vec::with_capacity(7 * model.nv());
            for placement in &data.joint_placements {
                row.extend(pose7(placement));
            }
            poses.push(row);
            let t = frame_placement(model, &data, model.tip_frame).translation;
            tool.extend(t.iter().map(|&x| round(x)));
        }
        let (bodies, geometry, notes) = robot_bodies(model);
        let tip = &model.frames[model.tip_frame].name;
        Ok(Self {
            title: format!("armkit view: {}", model.name),
            geometry: geometry.into(),
            notes,
            bodies,
            dt,
            poses,
            scene: Vec::new(),
            paths: vec![Polyline {
                name: format!("{tip} path"),
                color: "#c2185b".into(),
                points: tool,
            }],
        })
    }
}

/// Arguments of `armkit view`.
#[derive(clap::Args, Clone, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    pub robot: crate::robot::RobotArgs,
    /// Joint path: {"path": [[q...], ...]}, an array of joint vectors, or `armkit traj` JSON
    /// output. Without it the robot is shown at q = 0.
    #[arg(long)]
    pub path: Option<PathBuf>,
    /// Scene JSON (MotionBenchMaker style: box, cylinder, sphere, mesh).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Output HTML file.
    #[arg(short = 'o', long, default_value = "armkit-view.html")]
    pub output: PathBuf,
    /// Display frames per path segment (linear interpolation between waypoints).
    #[arg(long, default_value_t = 30)]
    pub frames_per_segment: usize,
    /// Playback rate [frames/s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 30.0)]
    pub fps: f64,
}

/// Runs `armkit view`: writes the viewer page and prints a summary.
pub fn run(args: &ViewArgs) -> Result<Value> {
    ensure!(
        args.fps > 0.0 && args.fps.is_finite(),
        "--fps must be positive"
    );
    let model = args.robot.load()?;
    let frames = match &args.path {
        Some(p) => load_path(p, args.frames_per_segment, args.fps)?,
        None => vec![vec![0.0; model.nv()]],
    };
    let mut data = ViewerData::new(&model, &frames, 1.0 / args.fps)?;
    if let Some(scene) = &args.scene {
        let text = std::fs::read_to_string(scene)
            .with_context(|| format!("reading {}", scene.display()))?;
        let dir = scene.parent().unwrap_or(Path::new("."));
        data.scene = scene_items(&text, dir).with_context(|| format!("{}", scene.display()))?;
    }
    write_viewer(&args.output, &data)?;
    Ok(serde_json::json!({
        "output": args.output,
        "frames": data.poses.len(),
        "geometry": data.geometry,
        "scene_objects": data.scene.len(),
        "notes": data.notes,
    }))
}

/// Reads a joint path file: `{"path": [[q...], ...]}`, a bare array of configurations, or the
/// JSON output of `armkit traj` (`{"t": [...], "position": [[q...], ...]}`, resampled at `fps`).
/// Returns the display frames.
pub fn load_path(path: &Path, frames_per_segment: usize, fps: f64) -> Result<Vec<Vec<f64>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let value: Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not valid JSON", path.display()))?;
    let configurations = |v: &Value| -> Result<Vec<Vec<f64>>> {
        serde_json::from_value(v.clone()).context("expected an array of joint vectors")
    };
    let frames = if let Some(waypoints) = value.get("path") {
        interpolate_waypoints(&configurations(waypoints)?, frames_per_segment)
    } else if let (Some(t), Some(q)) = (value.get("t"), value.get("position")) {
        let times: Vec<f64> = serde_json::from_value(t.clone()).context("field 't'")?;
        resample_linear(&times, &configurations(q)?, fps)?
    } else if value.is_array() {
        interpolate_waypoints(&configurations(&value)?, frames_per_segment)
    } else {
        bail!(
            "{}: expected {{\"path\": [[q...]]}}, an array of joint vectors or `armkit traj` JSON",
            path.display()
        )
    };
    ensure!(
        !frames.is_empty(),
        "{} holds no configuration",
        path.display()
    );
    Ok(frames)
}

/// Scene objects from a MotionBenchMaker-style scene (read by [`Scene::from_mbm_json`]: `box`,
/// `cylinder`, `sphere`, `mesh` with `file` relative to `mesh_dir`), meshes decimated to
/// [`MAX_MESH_TRIANGLES`].
pub fn scene_items(json: &str, mesh_dir: &Path) -> Result<Vec<ViewItem>> {
    let scene = Scene::from_mbm_json(json, mesh_dir)?;
    let mut items = Vec::with_capacity(scene.objects().len());
    for o in scene.objects() {
        let shape = match o.shape.kind() {
            ShapeKind::Box { half_extents } => ViewShape::Box {
                size: [half_extents.x, half_extents.y, half_extents.z].map(|h| 2.0 * h),
            },
            ShapeKind::Cylinder {
                radius,
                half_length,
            } => ViewShape::Cylinder {
                radius: *radius,
                length: 2.0 * half_length,
            },
            ShapeKind::Capsule {
                radius,
                half_length,
            } => ViewShape::Capsule {
                radius: *radius,
                length: 2.0 * half_length,
            },
            ShapeKind::Sphere { radius } => ViewShape::Sphere { radius: *radius },
            ShapeKind::Mesh(mesh) => mesh_shape(mesh),
            _ => bail!("scene object {:?}: cannot draw its shape", o.name),
        };
        let p = o.pose.translation.vector;
        let item = item(
            o.name.clone(),
            shape,
            &o.pose.rotation,
            [p.x, p.y, p.z],
            SCENE_COLOR,
            0.85,
        );
        items.push(item);
    }
    Ok(items)
}

/// The complete HTML page.
pub fn html(data: &ViewerData) -> String {
    // `</` cannot end the JSON script element when written as `<\/`, which JSON reads back as `</`.
    let json = serde_json::to_string(data)
        .expect("viewer data serialises")
        .replace("</", "<\\/");
    let title = data
        .title
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    let mut out = String::with_capacity(THREE_JS.len() + json.len() + TEMPLATE.len() + 8192);
    let mut rest = TEMPLATE;
    for (marker, value) in [
        ("{{TITLE}}", title.as_str()),
        ("{{DATA}}", json.as_str()),
        ("{{THREE}}", THREE_JS),
        ("{{VIEWER}}", VIEWER_JS),
    ] {
        let (head, tail) = rest
            .split_once(marker)
            .expect("the viewer template holds every marker once, in order");
        out.push_str(head);
        out.push_str(value);
        rest = tail;
    }
    out.push_str(rest);
    out
}

/// Writes the viewer page to `path` atomically.
pub fn write_viewer(path: &Path, data: &ViewerData) -> Result<()> {
    write_atomic(path, html(data).as_bytes())
}

fn round(x: f64) -> f64 {
    (x * 1e5).round() / 1e5
}

fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k].map(round)
}

fn pose7(t: &Se3) -> [f64; 7] {
    let p = t.translation;
    let [w, x, y, z] = wxyz(&t.quaternion());
    [round(p.x), round(p.y), round(p.z), w, x, y, z]
}

fn item(
    name: String,
    shape: ViewShape,
    q: &UnitQuaternion<f64>,
    position: [f64; 3],
    color: &str,
    opacity: f64,
) -> ViewItem {
    ViewItem {
        name,
        shape,
        position: position.map(round),
        quaternion_wxyz: wxyz(q),
        color: color.into(),
        opacity,
    }
}

/// Robot bodies, the geometry source and notes about fallbacks.
fn robot_bodies(model: &Model) -> (Vec<ViewBody>, &'static str, Vec<String>) {
    let mut notes = Vec::new();
    for (source, set) in [("visual", &model.visuals), ("collision", &model.collisions)] {
        if set.is_empty() {
            continue;
        }
        match geometry_bodies(model, set) {
            Ok(bodies) => return (bodies, source, notes),
            Err(e) => notes.push(format!("{source} geometry not shown: {e:#}")),
        }
    }
    (chain_bodies(model), "dh", notes)
}

fn empty_bodies(model: &Model) -> Vec<ViewBody> {
    std::iter::once("base")
        .chain(model.joints.iter().map(|j| j.name.as_str()))
        .map(|name| ViewBody {
            name: name.into(),
            items: Vec::new(),
        })
        .collect()
}

fn body_index(parent: Option<usize>) -> usize {
    parent.map_or(0, |j| j + 1)
}

fn geometry_bodies(model: &Model, set: &[Geometry]) -> Result<Vec<ViewBody>> {
    let mut bodies = empty_bodies(model);
    let mut meshes: HashMap<&str, ViewShape> = HashMap::new();
    for g in set {
        let shape = match &g.shape {
            Shape::Box { size } => ViewShape::Box {
                size: [size.x, size.y, size.z],
            },
            Shape::Cylinder { radius, length } => ViewShape::Cylinder {
                radius: *radius,
                length: *length,
            },
            Shape::Capsule { radius, length } => ViewShape::Capsule {
                radius: *radius,
                length: *length,
            },
            Shape::Sphere { radius } => ViewShape::Sphere { radius: *radius },
            Shape::Mesh { path, scale } => match meshes.get(path.as_str()) {
                Some(shape) => shape.clone(),
                None => {
                    let shape = load_mesh(Path::new(path), scale)?;
                    meshes.insert(path, shape.clone());
                    shape
                }
            },
        };
        let b = body_index(g.parent);
        let p = g.placement.translation;
        let color = ROBOT_COLORS[b % 2];
        let q = g.placement.quaternion();
        bodies[b]
            .items
            .push(item(g.link.clone(), shape, &q, [p.x, p.y, p.z], color, 1.0));
    }
    Ok(bodies)
}

/// Cylinders along the joint axes and capsules between consecutive joint origins (first along
/// the parent's axis, then across), for models without geometry such as DH presets.
fn chain_bodies(model: &Model) -> Vec<ViewBody> {
    let tip = &model.frames[model.tip_frame];
    let reach: f64 = model
        .joints
        .iter()
        .map(|j| j.placement.translation.norm())
        .sum::<f64>()
        + tip.placement.translation.norm();
    let r = (0.035 * reach).clamp(0.01, 0.06);
    let mut bodies = empty_bodies(model);
    bodies[0].items.push(item(
        "pedestal".into(),
        ViewShape::Cylinder {
            radius: 1.6 * r,
            length: r,
        },
        &UnitQuaternion::identity(),
        [0.0, 0.0, -0.5 * r],
        ROBOT_COLORS[1],
        1.0,
    ));
    for joint in &model.joints {
        let parent_axis = joint
            .parent
            .map_or(Vector3::z(), |p| model.joints[p].axis.vector());
        let b = body_index(joint.parent);
        let color = ROBOT_COLORS[b % 2];
        link(
            &mut bodies[b],
            parent_axis,
            joint.placement.translation,
            r,
            color,
        );
        // The joint housing: a short, wider cylinder along the axis, in the parent's colour.
        let housing_axis = joint.placement.rotation * joint.axis.vector();
        let p = joint.placement.translation;
        let q = z_to(&housing_axis);
        let housing = ViewShape::Cylinder {
            radius: 1.25 * r,
            length: 3.0 * r,
        };
        bodies[b].items.push(item(
            joint.name.clone(),
            housing,
            &q,
            [p.x, p.y, p.z],
            ROBOT_COLORS[(b + 1) % 2],
            1.0,
        ));
    }
    if let Some(j) = tip.parent {
        let axis = model.joints[j].axis.vector();
        let color = ROBOT_COLORS[(j + 1) % 2];
        link(
            &mut bodies[j + 1],
            axis,
            tip.placement.translation,
            0.7 * r,
            color,
        );
    }
    bodies
}

/// Capsules from the body origin to `to`: first along `axis`, then across.
fn link(body: &mut ViewBody, axis: Vector3<f64>, to: Vector3<f64>, radius: f64, color: &str) {
    let along = axis * axis.dot(&to);
    for (a, b) in [(Vector3::zeros(), along), (along, to)] {
        body.items.extend(segment(&a, &b, radius, color));
    }
}

fn z_to(dir: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), dir).unwrap_or_else(|| {
        // `dir` is -z (or zero): half a turn about x.
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn segment(a: &Vector3<f64>, b: &Vector3<f64>, radius: f64, color: &str) -> Option<ViewItem> {
    let d = b - a;
    let length = d.norm();
    if length < 1e-6 {
        return None;
    }
    let c = (a + b) / 2.0;
    Some(item(
        "link".into(),
        ViewShape::Capsule { radius, length },
        &z_to(&d),
        [c.x, c.y, c.z],
        color,
        1.0,
    ))
}

/// Loads an STL, OBJ or COLLADA mesh, scaled, with shared vertices merged and at most
/// [`MAX_MESH_TRIANGLES`] triangles.
fn load_mesh(path: &Path, scale: &Vector3<f64>) -> Result<ViewShape> {
    Ok(mesh_shape(&TriangleMesh::load(path, *scale)?))
}

/// A mesh as the page draws it: decimated to [`MAX_MESH_TRIANGLES`], coordinates rounded.
fn mesh_shape(mesh: &TriangleMesh) -> ViewShape {
    let (v, t) = mesh.decimated(MAX_MESH_TRIANGLES);
    ViewShape::Mesh {
        vertices: v.iter().flat_map(|p| p.iter().map(|&x| round(x))).collect(),
        indices: t.into_iter().flatten().collect(),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The JSON blob embedded in a viewer page.
    pub(crate) fn embedded_json(html: &str) -> Value {
        let start = html
            .find(r#"<script type="application/json" id="armkit-data">"#)
            .expect("data element");
        let body = &html[start..];
        let body = &body[body.find('>').unwrap() + 1..];
        let end = body.find("</script>").unwrap();
        serde_json::from_str(&body[..end]).expect("embedded JSON parses")
    }

    #[test]
    fn interpolates_and_resamples() {
        let frames = interpolate_waypoints(&[vec![0.0, 0.0], vec![1.0, 2.0], vec![1.0, 0.0]], 4);
        assert_eq!(frames.len(), 9);
        assert_eq!(frames[2], vec![0.5, 1.0]);
        assert_eq!(frames[8], vec![1.0, 0.0]);
        let q = resample_linear(&[0.0, 1.0, 2.0], &[vec![0.0], vec![1.0], vec![3.0]], 4.0).unwrap();
        assert_eq!(q.len(), 9);
        assert!((q[6][0] - 2.0).abs() < 1e-12);
        assert!((q[8][0] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn preset_viewer_embeds_poses_geometry_and_scene() {
        // The UR5 preset has no collision geometry: the viewer draws its DH chain.
        let model = armkit::model::presets::preset("ur5").unwrap();
        let frames =
            interpolate_waypoints(&[vec![0.0; 6], vec![0.5, -1.0, 1.0, 0.0, 0.5, 0.0]], 10);
        let mut data = ViewerData::new(&model, &frames, 1.0 / 30.0).unwrap();
        let scene = r#"{"box": [{"name": "table", "half_extents": [0.4, 0.4, 0.02],
            "position": [0.5, 0, -0.02], "orientation_quat_xyzw": [0, 0, 0, 1]}],
            "cylinder": [{"radius": 0.05, "length": 0.3, "position": [0.4, 0.3, 0.15],
            "orientation_quat_xyzw": [0, 0, 0, 1]}],
            "sphere": [{"name": "ball </script>", "radius": 0.05, "position": [0.3, -0.3, 0.4]}]}"#;
        data.scene = scene_items(scene, Path::new(".")).unwrap();
        let page = html(&data);
        assert!(page.contains("WebGLRenderer"), "three.js is embedded");
        assert!(!page.contains("https://"), "no network resources");
        let json = embedded_json(&page);
        assert_eq!(json["geometry"], "dh");
        assert_eq!(json["bodies"].as_array().unwrap().len(), 7);
        let poses = json["poses"].as_array().unwrap();
        assert_eq!(poses.len(), 11);
        assert!(poses.iter().all(|p| p.as_array().unwrap().len() == 42));
        assert_eq!(json["scene"][2]["name"], "ball </script>");
        assert_eq!(
            json["scene"][1]["name"], "cylinder_0",
            "unnamed objects are numbered per kind"
        );
        assert_eq!(json["paths"][0]["points"].as_array().unwrap().len(), 33);
        // The last tool point is the FK of the last configuration.
        let mut d = Data::new(&model);
        forward_kinematics(&model, &mut d, &frames[10]).unwrap();
        let tool = frame_placement(&model, &d, model.tip_frame).translation;
        let x = json["paths"][0]["points"][30].as_f64().unwrap();
        assert!((x - tool.x).abs() < 1e-4);
    }

    #[test]
    fn urdf_viewer_falls_back_to_collision_meshes() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/robots/ur5");
        let urdf = std::fs::read_dir(root.join("ur_description/urdf"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "urdf"))
            .unwrap();
        let options = armkit_urdf::UrdfOptions {
            package_dirs: vec![root.clone()],
            ..Default::default()
        };
        let model = armkit_urdf::load_urdf(&urdf, &options).unwrap().model;
        let data = ViewerData::new(&model, &[vec![0.0; model.nv()]], 0.1).unwrap();
        assert_eq!(data.geometry, "collision", "notes: {:?}", data.notes);
        assert_eq!(
            data.notes.len(),
            1,
            "visual .dae files are not in the fixture"
        );
        let meshes = data
            .bodies
            .iter()
            .flat_map(|b| &b.items)
            .filter(|i| matches!(i.shape, ViewShape::Mesh { .. }))
            .count();
        assert!(meshes >= 6);
    }

    #[test]
    fn view_command_reads_traj_output_and_defaults_to_zero() {
        let dir = std::env::temp_dir().join(format!("armkit-view-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let traj = r#"{"dof": 6, "t": [0, 0.5, 1], "position": [[0,0,0,0,0,0],
            [0.5,0,0,0,0,0], [1,0,0,0,0,0]], "velocity": []}"#;
        std::fs::write(dir.join("traj.json"), traj).unwrap();
        let mut args = ViewArgs {
            robot: crate::robot::RobotArgs {
                robot: "ur5e".into(),
                tip: None,
                package_dir: Vec::new(),
                lock: Vec::new(),
            },
            path: Some(dir.join("traj.json")),
            scene: None,
            output: dir.join("view.html"),
            frames_per_segment: 30,
            fps: 10.0,
        };
        assert_eq!(run(&args).unwrap()["frames"], 11);
        let json = embedded_json(&std::fs::read_to_string(&args.output).unwrap());
        let pose = |k: usize| json["poses"][k].as_array().unwrap()[0..7].to_vec();
        assert_ne!(pose(5), pose(0), "joint 1 turns");
        assert_eq!(pose(10)[0..3], pose(0)[0..3], "about its own origin");
        assert!((json["dt"].as_f64().unwrap() - 0.1).abs() < 1e-12);
        args.path = None;
        assert_eq!(run(&args).unwrap()["frames"], 1);
        std::fs::write(dir.join("bad.json"), r#"{"q": []}"#).unwrap();
        args.path = Some(dir.join("bad.json"));
        assert!(run(&args).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
