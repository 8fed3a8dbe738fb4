pub mod spatial;
pub mod trajectory;
