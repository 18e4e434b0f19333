//! Every reader, with the first byte choosing the format: the header checks against
//! the file size in front of pcd-rs, las/laz and e57 must turn every input into a result.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pointenv::io::{read_cloud_from_bytes, Format, ReadOptions};

const FORMATS: [Format; 6] =
    [Format::Ply, Format::Pcd, Format::Las, Format::Laz, Format::E57, Format::Xyz];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else { return };
    let format = FORMATS[usize::from(pick) % FORMATS.len()];
    let _ = read_cloud_from_bytes(rest, format, &ReadOptions::default());
});
