//! The self-collision tables kept in a [`TableCache`]: a stored entry is read back instead of
//! rebuilt and gives the same answers; a corrupt, truncated or foreign entry is rejected and
//! rebuilt; another robot geometry gets another key; the disk cache writes atomically.

mod common;

use std::cell::RefCell;
use std::collections::HashMap;

use armkit_collision::Scene;
use armkit_planning::{
    ArmGeometry, DiskCache, JointSpace, Sampler, SphereChecker, StateValidityChecker, TableCache,
};
use common::{mbm, mbm_dir};

/// An in-memory cache that records what it was asked.
#[derive(Default)]
struct Recorder {
    entries: RefCell<HashMap<String, Vec<u8>>>,
    loads: RefCell<Vec<String>>,
    stores: RefCell<Vec<String>>,
    rejections: RefCell<Vec<String>>,
}

impl TableCache for Recorder {
    fn load(&self, key: &str) -> Option<Vec<u8>> {
        self.loads.borrow_mut().push(key.to_owned());
        self.entries.borrow().get(key).cloned()
    }

    fn store(&self, key: &str, bytes: &[u8]) {
        self.stores.borrow_mut().push(key.to_owned());
        self.entries
            .borrow_mut()
            .insert(key.to_owned(), bytes.to_vec());
    }

    fn rejected(&self, _key: &str, reason: &str) {
        self.rejections.borrow_mut().push(reason.to_owned());
    }
}

/// Validity of 3 000 seeded configurations, one at a time and in batches.
fn answers(checker: &mut SphereChecker, space: &JointSpace) -> Vec<bool> {
    let mut sampler = Sampler::new(11);
    let mut q = vec![0.0; space.dim()];
    let mut out = Vec::new();
    let mut batch = Vec::new();
    for _ in 0..3000 {
        sampler.sample(space, &mut q);
        out.push(checker.is_valid(&q));
        batch.extend_from_slice(&q);
        if batch.len() == 8 * q.len() {
            out.push(checker.all_valid(&batch, q.len()));
            batch.clear();
        }
    }
    out
}

#[test]
fn a_stored_entry_is_read_back_and_answers_the_same() {
    let m = mbm();
    let space = JointSpace::from_model(&m.model).unwrap();
    let scene = Scene::new();
    let mut fresh = SphereChecker::new(&m.model, &m.arm, &scene).unwrap();
    let cache = Recorder::default();
    let mut built = SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    assert_eq!(
        cache.stores.borrow().len(),
        1,
        "the first build stores its tables"
    );
    let key = cache.stores.borrow()[0].clone();
    assert_eq!(key.len(), 32);
    let mut read = SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    assert_eq!(
        cache.stores.borrow().len(),
        1,
        "the second build reads, not stores"
    );
    assert_eq!(*cache.loads.borrow(), vec![key.clone(), key]);
    assert!(cache.rejections.borrow().is_empty());
    let expected = answers(&mut fresh, &space);
    assert!(expected.iter().any(|&v| v) && expected.iter().any(|&v| !v));
    assert_eq!(answers(&mut built, &space), expected);
    assert_eq!(answers(&mut read, &space), expected);
    // Sixteen lanes share the same tables (the key does not depend on the width).
    let mut wide = SphereChecker::with_cache(&m.model, &m.arm, &scene, 16, Some(&cache)).unwrap();
    assert_eq!(cache.stores.borrow().len(), 1);
    let mut sixteen = SphereChecker::with_batch_width(&m.model, &m.arm, &scene, 16).unwrap();
    assert_eq!(answers(&mut wide, &space), answers(&mut sixteen, &space));
}

#[test]
fn corrupt_truncated_and_foreign_entries_are_rebuilt() {
    let m = mbm();
    let scene = Scene::new();
    let cache = Recorder::default();
    SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    let key = cache.stores.borrow()[0].clone();
    let good = cache.entries.borrow()[&key].clone();
    let tamper = |bytes: Vec<u8>| {
        cache.entries.borrow_mut().insert(key.clone(), bytes);
        cache.rejections.borrow_mut().clear();
        let stores = cache.stores.borrow().len();
        SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
        assert_eq!(
            cache.stores.borrow().len(),
            stores + 1,
            "rebuilt and stored"
        );
        assert_eq!(
            cache.entries.borrow()[&key],
            good,
            "the rebuilt entry is the good one"
        );
        cache.rejections.borrow()[0].clone()
    };
    let mut flipped = good.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x10;
    assert!(tamper(flipped).contains("checksum"));
    assert!(tamper(good[..good.len() / 2].to_vec()).contains("checksum"));
    assert!(tamper(good[..20].to_vec()).contains("format"));
    assert!(tamper(b"not a table set at all, just some text".to_vec()).contains("format"));
    let mut foreign = good.clone();
    foreign[8] ^= 1;
    assert!(tamper(foreign).contains("another robot"));
}

#[test]
fn another_geometry_gets_another_key() {
    let m = mbm();
    let scene = Scene::new();
    let cache = Recorder::default();
    SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    // Without the SRDF's exclusions the checked pairs differ.
    let unfiltered = ArmGeometry::from_model(&m.model, None).unwrap();
    SphereChecker::with_cache(&m.model, &unfiltered, &scene, 8, Some(&cache)).unwrap();
    // A sphere 1 mm larger.
    let text = std::fs::read_to_string(mbm_dir().join("ur5_spherized.urdf")).unwrap();
    let at = text.find("<sphere radius=\"").expect("a sphere") + "<sphere radius=\"".len();
    let end = at + text[at..].find('"').unwrap();
    let radius: f64 = text[at..end].parse().unwrap();
    let grown = format!("{}{}{}", &text[..at], radius + 1e-3, &text[end..]);
    let dir = std::env::temp_dir().join(format!("armkit-key-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("grown.urdf");
    std::fs::write(&path, grown).unwrap();
    let model = armkit_urdf::load_urdf(&path, &Default::default())
        .unwrap()
        .model;
    let srdf = std::fs::read_to_string(mbm_dir().join("ur5.srdf")).unwrap();
    let arm = ArmGeometry::from_model(&model, Some(&srdf)).unwrap();
    SphereChecker::with_cache(&model, &arm, &scene, 8, Some(&cache)).unwrap();
    let stores = cache.stores.borrow();
    assert_eq!(stores.len(), 3);
    assert!(stores[0] != stores[1] && stores[1] != stores[2] && stores[0] != stores[2]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn disk_cache_serves_a_second_checker_and_rejects_a_damaged_file() {
    let m = mbm();
    let scene = Scene::new();
    let dir = std::env::temp_dir().join(format!("armkit-disk-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cache = DiskCache::new(&dir);
    SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    let files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 1, "one entry, no temporary left: {files:?}");
    let entry = &files[0];
    let good = std::fs::read(entry).unwrap();
    SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    assert!(cache.warnings().is_empty(), "{:?}", cache.warnings());
    std::fs::write(entry, &good[..good.len() - 3]).unwrap();
    let cache = DiskCache::new(&dir);
    SphereChecker::with_cache(&m.model, &m.arm, &scene, 8, Some(&cache)).unwrap();
    let warnings = cache.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("rejected"), "{warnings:?}");
    assert_eq!(std::fs::read(entry).unwrap(), good, "the entry was rebuilt");
    std::fs::remove_dir_all(&dir).ok();
}
