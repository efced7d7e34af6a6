pub use articulate_runtime as runtime;
