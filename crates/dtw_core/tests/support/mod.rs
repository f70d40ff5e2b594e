#[path = "nao_impl.rs"]
pub mod nao;
