//! Inputs the fuzz targets (`fuzz/`) found to crash the loaders, kept as tests.

use armkit_urdf::{parse_dh_toml, LoadError};

/// A collision radius far below the link's length asked for more spheres than memory holds
/// (`radius = 1e-300` on a 0.4 m link: 4·10²⁹⁹ spheres); now a model error.
#[test]
fn dh_link_radius_too_small_for_its_spheres_is_an_error() {
    let toml =
        "convention = \"standard\"\n[[joint]]\na = 0.4\nalpha = 0.0\nd = 0.0\nradius = 1e-300\n";
    match parse_dh_toml(toml, "tiny") {
        Err(LoadError::Model(e)) => assert!(e.to_string().contains("collision spheres"), "{e}"),
        other => panic!("expected a model error, got {:?}", other.map(|m| m.nv())),
    }
    // A radius that needs a thousand spheres still builds.
    let ok = toml.replace("1e-300", "4e-4");
    assert_eq!(parse_dh_toml(&ok, "fine").unwrap().collisions.len(), 1001);
}
