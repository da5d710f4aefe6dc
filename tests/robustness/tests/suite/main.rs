//! The robustness suite of issue 6 (see tests/robustness/README.md).
mod probe;
