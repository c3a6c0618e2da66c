//! The profile reader on a fixed corpus: every error's whole message and place, every point read.
//!
//! The expected lines were written by the reader as it stood before its split into one function
//! per step (c. 2913ab4), so the split reads and refuses alike, byte for byte.
use ride_time::profile::MAX_PROFILE_BYTES;
use ride_time::{Profile, ProfileOptions};

fn corpus() -> Vec<(&'static str, ProfileOptions)> {
    let d = ProfileOptions::default;
    let opt =
        |delimiter: Option<char>, distance: Option<&str>, height: Option<&str>| ProfileOptions {
            delimiter,
            distance_column: distance.map(String::from),
            height_column: height.map(String::from),
        };
    vec![
        ("distance_m,height_m\n0,0\n1,0.5\n", d()),
        ("\u{feff}distance_mm;height_mm\r\n0;0\r\n1000;5\r\n", d()),
        ("  # c\n\n distance_m | height_m \n0|1\n# x\n2|3\n", d()),
        ("\"distance_m\"\t\"height_m\"\n0\t1\n2\t\"3\"\n", d()),
        ("", d()),
        ("# only\n\n", d()),
        ("1,2\n3,4\n", d()),
        ("d;h\n0;0\n", d()),
        ("distance_m;height_m,x\n0;0\n", opt(Some(','), None, None)),
        ("distance_m,height_m\n0,0\n", opt(Some('"'), None, None)),
        ("distance_m,height_m\n0,0\n", opt(Some('é'), None, None)),
        ("distance_m,height_m,height_mm\n0,0,0\n", d()),
        ("distance_m,distance_mm,height_m\n0,0,0\n", d()),
        ("x_m,y\n0,0\n1,1\n", opt(None, Some("x_m"), Some("y"))),
        ("x_m,y_mm\n0,0\n1,1\n", opt(None, Some("x_m"), Some("z_mm"))),
        ("x_m,y_mm\n0,0\n1,1\n", opt(None, Some("x_m"), Some("y_mm"))),
        ("distance_m,height_m\n0,0\n1\n", d()),
        ("distance_m,height_m\n0,0\n1,2,3\n", d()),
        ("distance_m,height_m\n0,0\n1,abc\n", d()),
        ("distance_m,height_m\n0,0\n1,inf\n", d()),
        ("distance_m,height_m\n0,0\n1,1e5\n", d()),
        ("distance_m,height_m\n0,0\n2e9,1\n", d()),
        ("distance_m,height_m\n0,0\n0,1\n", d()),
        ("distance_m,height_m\n1,0\n0.5,1\n", d()),
        ("distance_m,height_m\n0,0\n", d()),
        ("distance_m,height_m\n", d()),
        ("distance_m,height_m\n0,0\n1,\"unterminated\n", d()),
        ("distance_m,height_m\n0,0\n1, 2 \n  3 ,4\n", d()),
        ("distance_mm,height_mm\n0,1e300\n1,2\n", d()),
        ("time_s,height_mm,q,distance_m\n0,0,a,0\n0.1,10,b,1\n", d()),
        ("distance_m height_m\n0 0\n1 1\n", d()),
    ]
}

fn described(text: &str, options: &ProfileOptions) -> String {
    match Profile::from_csv_with(text, "c.csv", options) {
        Ok(p) => format!("ok {:?} {:?}", p.distance_m(), p.height_m()),
        Err(e) => format!("error {:?} {e}", (e.line, e.column, e.role)),
    }
}

const EXPECTED: &str = include_str!("data/profile_corpus.txt");

#[test]
fn the_reader_reads_and_refuses_the_corpus_as_before() {
    let mut got: Vec<String> = corpus().iter().map(|(t, o)| described(t, o)).collect();
    let big = "x".repeat(MAX_PROFILE_BYTES + 1);
    got.push(described(&big, &ProfileOptions::default()));
    let expected: Vec<&str> = EXPECTED.lines().collect();
    assert_eq!(got.len(), expected.len());
    for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(g, e, "case {i}");
    }
}
