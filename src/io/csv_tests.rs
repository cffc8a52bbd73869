//! Tests of the one CSV reader ([`super::csv`]): quoting, CRLF, a byte-order
//! mark, comments, true line numbers (rust-csv#208) and the fault messages.

use super::csv::{record_start_line, CsvReader, Finite};
use approx::assert_relative_eq;
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
struct Obs {
    frame: i64,
    u_px: Finite,
    v_px: Finite,
}

fn reader(text: &str) -> CsvReader<&[u8]> {
    CsvReader::from_reader(
        Path::new("t.csv"),
        text.as_bytes(),
        &["frame", "u_px", "v_px"],
        false,
    )
    .unwrap()
}

fn all(text: &str) -> Result<Vec<(usize, Obs)>, String> {
    let mut r = reader(text);
    let mut out = Vec::new();
    while let Some(o) = r.next_row::<Obs>().map_err(|e| e.to_string())? {
        out.push((r.line(), o));
    }
    Ok(out)
}

#[test]
fn quoted_fields_are_read() {
    let rows = all("\"frame\",u_px,\"v_px\"\n\"3\",\" 1.5 \",\"2\"\n").unwrap();
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0].1.frame, 3);
    assert_relative_eq!(rows[0].1.u_px.0, 1.5);
    // A quoted comma does not split a field: three fields, the middle bad.
    let e = all("frame,u_px,v_px\n1,\"2,5\",3\n").unwrap_err();
    assert_eq!(
        e,
        "t.csv:2:2: column `u_px`: cannot read \"2,5\" as a number"
    );
}

#[test]
fn crlf_line_ends_are_read() {
    let rows = all("frame,u_px,v_px\r\n1,2,3\r\n\r\n2,4,5.5\r\n").unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!((rows[0].0, rows[1].0), (2, 4));
    assert_relative_eq!(rows[1].1.v_px.0, 5.5);
    let e = all("frame,u_px,v_px\r\n1,2,3\r\n2,4,x\r\n").unwrap_err();
    assert_eq!(e, "t.csv:3:3: column `v_px`: cannot read \"x\" as a number");
}

#[test]
fn a_byte_order_mark_is_not_part_of_the_first_column() {
    let r = reader("\u{feff}frame,u_px,v_px\n1,2,3\n");
    assert_eq!(r.names()[0], "frame");
    let e = CsvReader::from_reader(
        Path::new("t.csv"),
        "\u{feff}frame,u_px\n".as_bytes(),
        &["frame", "u_px", "v_px"],
        false,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(!e.contains('\u{feff}'), "{e}");
    assert_eq!(
        e,
        "t.csv:1: bad header `frame,u_px`: column `v_px` is missing (expected `frame,u_px,v_px`)"
    );
}

#[test]
fn a_bad_value_after_a_blank_line_is_reported_at_its_true_line() {
    // rust-csv's record position would say line 3 (rust-csv#208).
    let e = all("frame,u_px,v_px\n1,2,3\n\n2,12x.5,3\n").unwrap_err();
    assert_eq!(
        e,
        "t.csv:4:2: column `u_px`: cannot read \"12x.5\" as a number"
    );
}

#[test]
fn record_start_line_corrects_the_position_after_blank_lines() {
    let text = "a\n\n\nb\n\"c\nd\"\ne";
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_reader(std::io::Read::chain(text.as_bytes(), &b"\n"[..]));
    let mut rec = csv::ByteRecord::new();
    let mut lines = Vec::new();
    while r.read_byte_record(&mut rec).unwrap() {
        lines.push(record_start_line(r.position(), &rec));
    }
    assert_eq!(lines, [1, 4, 5, 7]);
}

#[test]
fn field_numbers_and_kinds_are_in_messages() {
    let e = all("frame,u_px,v_px\n1.5,2,3\n").unwrap_err();
    assert_eq!(
        e,
        "t.csv:2:1: column `frame`: cannot read \"1.5\" as an integer frame number"
    );
    let e = all("v_px,frame,u_px\n1,2,inf\n").unwrap_err();
    assert_eq!(e, "t.csv:2:3: column `u_px`: \"inf\" is not finite");
    let e = all("frame,u_px,v_px\n1,2\n").unwrap_err();
    assert_eq!(e, "t.csv:2: 2 fields, the header has 3");
}

#[test]
fn header_faults_keep_their_messages() {
    let head = |h: &str, extra: bool| {
        CsvReader::from_reader(Path::new("g.csv"), h.as_bytes(), &["a", "b"], extra)
            .err()
            .map(|e| e.to_string())
    };
    assert_eq!(
        head("a,b,a\n", true).unwrap(),
        "g.csv:1: bad header `a,b,a`: column `a` appears twice (expected `a,b`)"
    );
    assert_eq!(
        head("a , b,w\n", false).unwrap(),
        "g.csv:1: bad header `a , b,w`: column `w` is not expected (expected `a,b`)"
    );
    assert!(head("a,b,w\n", true).is_none());
    assert_eq!(
        head("# only a comment\n\n", false).unwrap(),
        "g.csv: the file is empty (expected a header line `a,b`)"
    );
}

#[test]
fn not_utf8_is_a_read_fault_at_its_line() {
    let bytes = b"frame,u_px,v_px\n0,1,1\n0,\xff,1\n";
    let mut r = CsvReader::from_reader(
        Path::new("g.csv"),
        &bytes[..],
        &["frame", "u_px", "v_px"],
        false,
    )
    .unwrap();
    assert!(r.next_row::<Obs>().unwrap().is_some());
    let e = r.next_row::<Obs>().unwrap_err();
    assert_eq!(e.to_string(), "g.csv:3: cannot read");
    assert_eq!(
        crate::error::describe_chain(&e),
        "g.csv:3: cannot read: stream did not contain valid UTF-8"
    );
}

#[test]
fn char_columns_count_characters() {
    let mut r = CsvReader::start(Path::new("t.csv"), " é , b,c\n1, 2 ,x\n".as_bytes()).unwrap();
    assert_eq!(r.char_column(0), 2);
    assert_eq!(r.char_column(1), 6);
    assert!(r.next_record().unwrap());
    assert_eq!((r.char_column(1), r.char_column(2)), (4, 7));
    assert_eq!(r.record_text(), "1, 2 ,x");
}
