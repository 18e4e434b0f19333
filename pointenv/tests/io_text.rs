//! The hand-written text reader: separators, headers, column layouts.

use glam::DVec3;
use pointenv::io::{read_cloud_from_bytes, Format, ReadOptions, ReadResult};

fn read(text: &str) -> ReadResult {
    read_cloud_from_bytes(text.as_bytes(), Format::Xyz, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn separators_whitespace_comma_semicolon_and_crlf() {
    for text in [
        "1 2 3\n4\t5  6\n",
        "1,2,3\n4, 5 ,6\n",
        "1;2;3\r\n4;5;6\r\n",
        "\u{feff}1 2 3\n\n   \n4 5 6",
    ] {
        let r = read(text);
        assert_eq!(
            r.cloud.positions,
            [DVec3::new(1.0, 2.0, 3.0), DVec3::new(4.0, 5.0, 6.0)],
            "{text:?}"
        );
        assert!(r.cloud.intensity.is_none() && r.cloud.colors.is_none());
    }
}

#[test]
fn positional_columns_by_count() {
    let r = read("1 2 3 40\n");
    assert_eq!(r.cloud.intensity, Some(vec![40.0]));
    assert!(r.cloud.colors.is_none());
    let r = read("1 2 3 10 20 30\n");
    assert!(r.cloud.intensity.is_none());
    assert_eq!(r.cloud.colors, Some(vec![[10, 20, 30]]));
    let r = read("1 2 3 -5 10 20 30 99 99\n");
    assert_eq!(r.cloud.intensity, Some(vec![-5.0]));
    assert_eq!(r.cloud.colors, Some(vec![[10, 20, 30]]));
}

#[test]
fn headers_name_columns_in_any_order() {
    let r = read("intensity,Z,y,X,blue,green,red\n7,3,2,1,30,20,10\n");
    assert_eq!(r.cloud.positions, [DVec3::new(1.0, 2.0, 3.0)]);
    assert_eq!(r.cloud.intensity, Some(vec![7.0]));
    assert_eq!(r.cloud.colors, Some(vec![[10, 20, 30]]));
    let r = read("//X,Y,Z,R,G,B\n1,2,3,4,5,6\n");
    assert_eq!(r.cloud.colors, Some(vec![[4, 5, 6]]));
    // A header without x y z: positional.
    let r = read("easting northing height\n1 2 3\n");
    assert_eq!(r.cloud.positions, [DVec3::new(1.0, 2.0, 3.0)]);
}

#[test]
fn pts_count_line_and_comments_are_skipped() {
    let r = read("2\n1 2 3 0 1 2 3\n4 5 6 0 4 5 6\n");
    assert_eq!(r.points_read, 2);
    let r = read("# exported\n% matlab\n// a note\n1 2 3\n# mid comment\n4 5 6\n");
    assert_eq!(r.points_read, 2);
}

#[test]
fn sixteen_bit_colours_are_scaled_only_when_present() {
    let r = read("0 0 0 65535 32768 0\n0 0 0 255 0 0\n");
    assert_eq!(r.cloud.colors, Some(vec![[255, 128, 0], [0, 0, 0]]));
    let r = read("0 0 0 255 128 0\n");
    assert_eq!(r.cloud.colors, Some(vec![[255, 128, 0]]));
}

#[test]
fn progress_counts_bytes() {
    let text = "1 2 3\n".repeat(100_000);
    let mut last = (0, 0);
    let r = pointenv::io::read_cloud_with_progress(
        &{
            let p =
                std::env::temp_dir().join(format!("pointenv-io-text-{}.xyz", std::process::id()));
            std::fs::write(&p, &text).unwrap();
            p
        },
        &ReadOptions::default(),
        &mut |d, t| last = (d, t),
    )
    .unwrap();
    assert_eq!(r.points_read, 100_000);
    assert_eq!(last, (text.len() as u64, text.len() as u64));
}
