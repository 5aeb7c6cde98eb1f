//! The package's library: the code both binaries share (`common`), built once and linked by
//! `tmlc` and `tmlrt` alike. It is no API of its own; the binaries are the package's product.

pub mod common;
