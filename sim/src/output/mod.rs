//! Output: what people look at (PNG frames, colour-mapped depth, instance masks, top-down maps,
//! GIFs, charts) and the dataset folders `hearth gen` writes.

mod alfred_layouts;
mod chart;
mod dataset_writer;
mod files;
mod image;
mod map;

pub use alfred_layouts::{AlfredLayout, alfred_layout, write_alfred_layout};
pub use chart::{Series, line_chart, stacked};
pub use dataset_writer::{
    GenReport, GenSpec, MAX_ATTEMPTS, SplitSummary, dataset_splits, generate_split, pending,
    remove_stale_temporaries, write_episode, write_manifest,
};
pub use files::{encode_gif, encode_png, read_png, write_atomic, write_png};
pub use image::{RgbImage, depth_image, instance_colour, instance_image, rgb_image};
pub use map::{authored_map, top_down_map};
