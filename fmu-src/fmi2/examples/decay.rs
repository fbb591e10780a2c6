//! The `Decay` reference model as an FMI 2.0 co-simulation cdylib (`libdecay.so`), driven by the
//! C-ABI tests in `tests/c_abi.rs` and packaged by `cargo run -p packaging -- --example`.

fmi2::export_fmi2!(fmi2::demo::Decay);
