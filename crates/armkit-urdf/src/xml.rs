//! The URDF document read with roxmltree, as leniently as urdfdom (what pinocchio uses): only
//! `<link>` and `<joint>` children of `<robot>` are read, and of those only what a model needs
//! (origins, inertials, geometry, axes, limits, mimic); materials, textures, Gazebo and
//! transmission elements are ignored. Missing optional values take the URDF defaults.

use crate::LoadError;

/// `<origin xyz rpy>` [m, rad].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Origin {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// `<inertial>`: mass \[kg\] and inertia [kg·m²] about the CoM in the `origin` frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inertial {
    pub origin: Origin,
    pub mass: f64,
    /// `ixx, iyy, izz, ixy, ixz, iyz`.
    pub inertia: [f64; 6],
}

/// `<geometry>` of a visual or collision element [m].
#[derive(Clone, Debug)]
pub(crate) enum GeometryXml {
    Box([f64; 3]),
    Cylinder { radius: f64, length: f64 },
    Capsule { radius: f64, length: f64 },
    Sphere(f64),
    Mesh { filename: String, scale: [f64; 3] },
}

/// A `<visual>` or `<collision>` element.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    pub origin: Origin,
    pub geometry: GeometryXml,
}

/// A `<link>`.
#[derive(Clone, Debug)]
pub(crate) struct LinkXml {
    pub name: String,
    pub inertial: Option<Inertial>,
    pub visuals: Vec<Element>,
    pub collisions: Vec<Element>,
}

/// `<limit>` (missing attributes are 0, as in urdfdom).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Limit {
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
}

/// A `<joint>`.
#[derive(Clone, Debug)]
pub(crate) struct JointXml {
    pub name: String,
    /// The `type` attribute.
    pub kind: String,
    pub parent: String,
    pub child: String,
    pub origin: Origin,
    /// `<axis xyz>`, default `(1, 0, 0)`.
    pub axis: [f64; 3],
    pub limit: Limit,
    /// `<dynamics damping friction>` (missing attributes are 0, as in urdfdom).
    pub damping: f64,
    pub friction: f64,
    /// The joint named by `<mimic joint>`.
    pub mimic: Option<String>,
}

/// A `<robot>`: links and joints in file order.
#[derive(Clone, Debug)]
pub(crate) struct RobotXml {
    pub name: String,
    pub links: Vec<LinkXml>,
    pub joints: Vec<JointXml>,
}

type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

fn syntax(node: Node, what: String) -> LoadError {
    let pos = node.document().text_pos_at(node.range().start);
    LoadError::UrdfSyntax(format!("line {}: {what}", pos.row))
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

fn required<'a>(node: Node<'a, '_>, attr: &str) -> Result<&'a str, LoadError> {
    node.attribute(attr).ok_or_else(|| {
        syntax(
            node,
            format!("<{}> has no {attr} attribute", node.tag_name().name()),
        )
    })
}

fn number(node: Node, attr: &str, text: &str) -> Result<f64, LoadError> {
    text.trim().parse().map_err(|_| {
        syntax(
            node,
            format!(
                "<{} {attr}=\"{text}\">: not a number",
                node.tag_name().name()
            ),
        )
    })
}

/// An optional number attribute (`default` when absent).
fn scalar(node: Node, attr: &str, default: f64) -> Result<f64, LoadError> {
    node.attribute(attr)
        .map_or(Ok(default), |t| number(node, attr, t))
}

/// An optional three-number attribute (`default` when absent).
fn triple(node: Node, attr: &str, default: [f64; 3]) -> Result<[f64; 3], LoadError> {
    let Some(text) = node.attribute(attr) else {
        return Ok(default);
    };
    let values = text
        .split_whitespace()
        .map(|t| number(node, attr, t))
        .collect::<Result<Vec<_>, _>>()?;
    values.try_into().map_err(|_| {
        syntax(
            node,
            format!(
                "<{} {attr}=\"{text}\">: expected three numbers",
                node.tag_name().name()
            ),
        )
    })
}

fn origin(parent: Node) -> Result<Origin, LoadError> {
    match child(parent, "origin") {
        None => Ok(Origin::default()),
        Some(o) => Ok(Origin {
            xyz: triple(o, "xyz", [0.0; 3])?,
            rpy: triple(o, "rpy", [0.0; 3])?,
        }),
    }
}

fn inertial(node: Node) -> Result<Inertial, LoadError> {
    let mass = child(node, "mass").map_or(Ok(0.0), |m| scalar(m, "value", 0.0))?;
    let inertia = match child(node, "inertia") {
        None => [0.0; 6],
        Some(i) => {
            let mut v = [0.0; 6];
            for (k, attr) in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]
                .iter()
                .enumerate()
            {
                v[k] = scalar(i, attr, 0.0)?;
            }
            v
        }
    };
    Ok(Inertial {
        origin: origin(node)?,
        mass,
        inertia,
    })
}

fn geometry(element: Node, link: &str) -> Result<GeometryXml, LoadError> {
    let Some(g) = child(element, "geometry") else {
        return Err(syntax(
            element,
            format!(
                "<{}> of link '{link}' has no <geometry>",
                element.tag_name().name()
            ),
        ));
    };
    let Some(shape) = g.children().find(|c| c.is_element()) else {
        return Err(syntax(g, format!("empty <geometry> in link '{link}'")));
    };
    Ok(match shape.tag_name().name() {
        "box" => GeometryXml::Box(triple(shape, "size", [0.0; 3])?),
        "cylinder" => GeometryXml::Cylinder {
            radius: number(shape, "radius", required(shape, "radius")?)?,
            length: number(shape, "length", required(shape, "length")?)?,
        },
        "capsule" => GeometryXml::Capsule {
            radius: number(shape, "radius", required(shape, "radius")?)?,
            length: number(shape, "length", required(shape, "length")?)?,
        },
        "sphere" => GeometryXml::Sphere(number(shape, "radius", required(shape, "radius")?)?),
        "mesh" => GeometryXml::Mesh {
            filename: required(shape, "filename")?.to_owned(),
            scale: triple(shape, "scale", [1.0; 3])?,
        },
        other => {
            return Err(syntax(
                shape,
                format!("unknown geometry <{other}> in link '{link}'"),
            ))
        }
    })
}

fn elements(node: Node, tag: &str, link: &str) -> Result<Vec<Element>, LoadError> {
    let mut out = Vec::new();
    for e in node.children().filter(|c| c.has_tag_name(tag)) {
        out.push(Element {
            origin: origin(e)?,
            geometry: geometry(e, link)?,
        });
    }
    Ok(out)
}

fn link(node: Node) -> Result<LinkXml, LoadError> {
    let name = required(node, "name")?.to_owned();
    Ok(LinkXml {
        inertial: child(node, "inertial").map(inertial).transpose()?,
        visuals: elements(node, "visual", &name)?,
        collisions: elements(node, "collision", &name)?,
        name,
    })
}

fn joint(node: Node) -> Result<JointXml, LoadError> {
    let name = required(node, "name")?.to_owned();
    let link_of = |tag: &str| -> Result<String, LoadError> {
        let n = child(node, tag)
            .ok_or_else(|| syntax(node, format!("joint '{name}' has no <{tag}>")))?;
        Ok(required(n, "link")?.to_owned())
    };
    let limit = match child(node, "limit") {
        None => Limit::default(),
        Some(l) => Limit {
            lower: scalar(l, "lower", 0.0)?,
            upper: scalar(l, "upper", 0.0)?,
            velocity: scalar(l, "velocity", 0.0)?,
            effort: scalar(l, "effort", 0.0)?,
        },
    };
    let (damping, friction) = match child(node, "dynamics") {
        None => (0.0, 0.0),
        Some(d) => (scalar(d, "damping", 0.0)?, scalar(d, "friction", 0.0)?),
    };
    let kind = required(node, "type")?;
    if !matches!(
        kind,
        "revolute" | "continuous" | "prismatic" | "fixed" | "floating" | "planar"
    ) {
        return Err(syntax(
            node,
            format!("joint '{name}' has unknown type '{kind}'"),
        ));
    }
    Ok(JointXml {
        kind: kind.to_owned(),
        parent: link_of("parent")?,
        child: link_of("child")?,
        origin: origin(node)?,
        axis: child(node, "axis")
            .map_or(Ok([1.0, 0.0, 0.0]), |a| triple(a, "xyz", [1.0, 0.0, 0.0]))?,
        limit,
        damping,
        friction,
        mimic: child(node, "mimic")
            .map(|m| required(m, "joint").map(str::to_owned))
            .transpose()?,
        name,
    })
}

/// Whether the element belongs to xacro (by namespace or, undeclared, by prefix).
fn is_xacro(node: Node) -> bool {
    node.tag_name()
        .namespace()
        .is_some_and(|ns| ns.contains("xacro"))
}

/// Reads a URDF document. Xacro elements outside comments give [`LoadError::Xacro`] (with no
/// path: the caller knows it).
pub(crate) fn read(text: &str) -> Result<RobotXml, LoadError> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        Err(roxmltree::Error::UnknownNamespace(prefix, _)) if prefix == "xacro" => {
            return Err(LoadError::Xacro { path: None })
        }
        Err(e) => return Err(LoadError::UrdfSyntax(e.to_string())),
    };
    let root = doc.root_element();
    if doc.descendants().any(is_xacro) {
        return Err(LoadError::Xacro { path: None });
    }
    if !root.has_tag_name("robot") {
        return Err(LoadError::UrdfSyntax(format!(
            "the root element is <{}>, not <robot>",
            root.tag_name().name()
        )));
    }
    let mut robot = RobotXml {
        name: root.attribute("name").unwrap_or_default().to_owned(),
        links: Vec::new(),
        joints: Vec::new(),
    };
    for node in root.children().filter(|c| c.is_element()) {
        match node.tag_name().name() {
            "link" => robot.links.push(link(node)?),
            "joint" => robot.joints.push(joint(node)?),
            _ => {}
        }
    }
    Ok(robot)
}
