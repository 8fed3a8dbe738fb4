pub mod calibration;
pub mod spatial;
