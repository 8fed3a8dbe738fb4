//! Side-by-side IK benchmarks (see `benches/ik_peers.rs`); this library is empty.
