//! Python bindings of freeswing: the `freeswing` Python package (`import freeswing`), a thin
//! layer over the library built with PyO3 and maturin. Every computation is the library's; this
//! crate converts arguments (NumPy arrays, Python numbers and strings) into the library's values,
//! results into NumPy arrays and plain Python objects, and library errors into `ValueError`
//! (bad input, with the library's message) or `RuntimeError`.
//!
//! The bindings are behind the `python` feature, which maturin turns on
//! (`pip install ./crates/freeswing-py`); without it this crate compiles to nothing, so that the
//! Rust workspace builds and tests with the Rust toolchain alone. `docs/python.md` shows the
//! package in use.

#[cfg(feature = "python")]
mod python;
