//! The `aresky` command line as a library: each subcommand's module, and
//! the file formats the CLI reads (camera files, EXR inputs), so that tests
//! and the fuzz harness (`fuzz/`) reach them.

pub mod camera_file;
pub mod composite_cmd;
pub mod image_io;
pub mod options;
pub mod precompute_cmd;
pub mod query;
pub mod render;
pub mod sun;
pub mod truth;
pub mod view;
