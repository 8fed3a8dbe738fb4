//! Keeping what depends on the robot alone (the self-collision tables of the sphere checker,
//! about 150 ms to build for the spherized UR5) between processes.
//!
//! An entry is addressed by a digest of everything the tables are computed from: the chain's
//! joint frames at probe configurations, the spheres (centres, padded radii, lever arms), the
//! checked link pairs (the SRDF's exclusions applied) and the table format. A URDF or SRDF edit
//! that changes the geometry therefore changes the key, and one that does not (a comment, a
//! visual mesh) keeps it. Every entry carries its key and a checksum of its payload, and is
//! decoded with every index and length checked: a corrupt or stale entry is rebuilt (and
//! [`TableCache::rejected`] told why), never trusted.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A store of encoded table sets between processes.
pub trait TableCache {
    /// The entry stored under `key` (a hex digest), if any.
    fn load(&self, key: &str) -> Option<Vec<u8>>;
    /// Stores an entry under `key`; failures are the store's to report.
    fn store(&self, key: &str, bytes: &[u8]);
    /// The entry under `key` was unusable (`reason`) and is being rebuilt.
    fn rejected(&self, key: &str, reason: &str);
}

/// A [`TableCache`] in a directory, one file per key, written atomically (a temporary file in
/// the same directory, synced, then renamed over the entry). Failures to read or write are
/// kept as warnings ([`DiskCache::warnings`]); planning goes on without the cache.
#[derive(Debug)]
pub struct DiskCache {
    dir: PathBuf,
    warnings: Mutex<Vec<String>>,
}

impl DiskCache {
    /// A cache in `dir` (created on the first store).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            warnings: Mutex::new(Vec::new()),
        }
    }

    /// The user's cache: `$ARMKIT_CACHE_DIR`, else `$XDG_CACHE_HOME/armkit`, else
    /// `$HOME/.cache/armkit`; `None` when none of them is set.
    pub fn from_env() -> Option<Self> {
        let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
        let dir = var("ARMKIT_CACHE_DIR")
            .map(PathBuf::from)
            .or_else(|| var("XDG_CACHE_HOME").map(|d| Path::new(&d).join("armkit")))
            .or_else(|| var("HOME").map(|d| Path::new(&d).join(".cache").join("armkit")))?;
        Some(Self::new(dir))
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file of `key`.
    pub fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("self-tables-{key}.bin"))
    }

    /// What went wrong so far (unreadable, unwritable or rejected entries).
    pub fn warnings(&self) -> Vec<String> {
        self.warnings.lock().map(|w| w.clone()).unwrap_or_default()
    }

    fn warn(&self, message: String) {
        if let Ok(mut w) = self.warnings.lock() {
            w.push(message);
        }
    }

    fn write(&self, key: &str, bytes: &[u8]) -> std::io::Result<()> {
        fs::create_dir_all(&self.dir)?;
        let path = self.path(key);
        let tmp = self
            .dir
            .join(format!(".self-tables-{key}.{}.tmp", std::process::id()));
        let result = (|| {
            let mut file = fs::File::create(&tmp)?;
            file.write_all(bytes)?;
            file.sync_all()?;
            fs::rename(&tmp, &path)
        })();
        if result.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        result
    }
}

impl TableCache for DiskCache {
    fn load(&self, key: &str) -> Option<Vec<u8>> {
        let path = self.path(key);
        match fs::read(&path) {
            Ok(bytes) => Some(bytes),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => {
                self.warn(format!("cannot read cache entry {}: {e}", path.display()));
                None
            }
        }
    }

    fn store(&self, key: &str, bytes: &[u8]) {
        if let Err(e) = self.write(key, bytes) {
            self.warn(format!(
                "cannot write cache entry {}: {e}",
                self.path(key).display()
            ));
        }
    }

    fn rejected(&self, key: &str, reason: &str) {
        self.warn(format!(
            "cache entry {} rejected ({reason}); rebuilt",
            self.path(key).display()
        ));
    }
}

/// A 128-bit FNV-1a digest (two 64-bit lanes with different offset bases): a cache key and a
/// payload checksum, not a cryptographic hash.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Digest {
    a: u64,
    b: u64,
}

impl Digest {
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    pub(crate) fn new() -> Self {
        Self {
            a: 0xcbf2_9ce4_8422_2325,
            b: 0x6c62_272e_07bb_0142,
        }
    }

    pub(crate) fn bytes(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.a = (self.a ^ byte as u64).wrapping_mul(Self::PRIME);
            self.b = (self.b ^ byte as u64)
                .wrapping_mul(Self::PRIME)
                .rotate_left(5);
        }
    }

    pub(crate) fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }

    pub(crate) fn f32(&mut self, v: f32) {
        self.bytes(&v.to_bits().to_le_bytes());
    }

    pub(crate) fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }

    pub(crate) fn value(&self) -> [u8; 16] {
        let mut out = [0; 16];
        out[..8].copy_from_slice(&self.a.to_le_bytes());
        out[8..].copy_from_slice(&self.b.to_le_bytes());
        out
    }

    pub(crate) fn hex(&self) -> String {
        self.value().iter().map(|b| format!("{b:02x}")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_cache_round_trips_and_reports_failures() {
        let dir = std::env::temp_dir().join(format!("armkit-cache-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let cache = DiskCache::new(&dir);
        assert_eq!(cache.load("k"), None);
        cache.store("k", b"abc");
        assert_eq!(cache.load("k").as_deref(), Some(&b"abc"[..]));
        cache.store("k", b"de");
        assert_eq!(cache.load("k").as_deref(), Some(&b"de"[..]));
        // No temporary file is left behind.
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        assert!(cache.warnings().is_empty());
        cache.rejected("k", "checksum");
        assert!(cache.warnings()[0].contains("checksum"));
        // A store that cannot be written (the directory is a file) warns and goes on.
        let blocked = DiskCache::new(dir.join("self-tables-k.bin"));
        blocked.store("x", b"1");
        assert!(blocked.warnings()[0].contains("cannot write"));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn digest_separates_inputs() {
        let mut a = Digest::new();
        a.f64(1.0);
        let mut b = Digest::new();
        b.f64(1.0 + f64::EPSILON);
        assert_ne!(a.value(), b.value());
        assert_eq!(a.hex().len(), 32);
    }
}
