//! JSON as whirl prints it: objects indented one key per line, arrays of numbers (and other
//! scalars) on one line, arrays of objects or arrays one element per line. A time history of
//! ten thousand samples is then one line per signal instead of ten thousand, which keeps the
//! keys readable and the output half the size of a fully indented one; any JSON reader reads it.

use serde::Serialize;
use serde_json::ser::Formatter;
use std::io::{self, Write};

/// `v` as whirl's JSON (module docs), with a final newline.
pub fn to_string<T: Serialize + ?Sized>(v: &T) -> serde_json::Result<String> {
    let mut out = Vec::with_capacity(4096);
    to_writer(&mut out, v)?;
    // serde_json writes UTF-8 only
    Ok(String::from_utf8(out).expect("serde_json writes UTF-8"))
}

/// Write `v` as whirl's JSON (module docs), with a final newline, to `w` as it is serialized.
pub fn to_writer<W: Write, T: Serialize + ?Sized>(mut w: W, v: &T) -> serde_json::Result<()> {
    let mut ser = serde_json::Serializer::with_formatter(&mut w, Layout::default());
    v.serialize(&mut ser)?;
    w.write_all(b"\n").map_err(serde_json::Error::io)
}

/// An open container: an object (whether it has a key yet) or an array (whether an element was a
/// container, and the separator of the element about to be written, held back until its kind
/// is known).
enum Frame {
    Object { keys: bool },
    Array { containers: bool, pending: Option<bool> },
}

/// The formatter of the module docs.
#[derive(Default)]
struct Layout {
    frames: Vec<Frame>,
}

impl Layout {
    fn indent<W: ?Sized + Write>(&self, w: &mut W) -> io::Result<()> {
        w.write_all(b"\n")?;
        for _ in 0..self.frames.len() {
            w.write_all(b"  ")?;
        }
        Ok(())
    }

    /// Write the held-back separator before an array element, now that its kind is known.
    fn element<W: ?Sized + Write>(&mut self, w: &mut W, container: bool) -> io::Result<()> {
        let Some(Frame::Array { containers, pending }) = self.frames.last_mut() else { return Ok(()) };
        let Some(first) = pending.take() else { return Ok(()) };
        if !first {
            w.write_all(b",")?;
        }
        if container {
            *containers = true;
            self.indent(w)
        } else if !first {
            w.write_all(b" ")
        } else {
            Ok(())
        }
    }
}

macro_rules! scalar {
    ($($name:ident: $t:ty),*) => {$(
        fn $name<W: ?Sized + Write>(&mut self, w: &mut W, value: $t) -> io::Result<()> {
            self.element(w, false)?;
            serde_json::ser::CompactFormatter.$name(w, value)
        }
    )*};
}

impl Formatter for Layout {
    scalar!(write_bool: bool, write_i8: i8, write_i16: i16, write_i32: i32, write_i64: i64, write_i128: i128,
        write_u8: u8, write_u16: u16, write_u32: u32, write_u64: u64, write_u128: u128, write_f32: f32, write_f64: f64,
        write_number_str: &str, write_raw_fragment: &str);

    fn write_null<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.element(w, false)?;
        w.write_all(b"null")
    }

    fn begin_string<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.element(w, false)?;
        w.write_all(b"\"")
    }

    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.element(w, true)?;
        self.frames.push(Frame::Array { containers: false, pending: None });
        w.write_all(b"[")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, _w: &mut W, first: bool) -> io::Result<()> {
        if let Some(Frame::Array { pending, .. }) = self.frames.last_mut() {
            *pending = Some(first);
        }
        Ok(())
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if let Some(Frame::Array { containers: true, .. }) = self.frames.pop() {
            self.indent(w)?;
        }
        w.write_all(b"]")
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.element(w, true)?;
        self.frames.push(Frame::Object { keys: false });
        w.write_all(b"{")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if let Some(Frame::Object { keys }) = self.frames.last_mut() {
            *keys = true;
        }
        if !first {
            w.write_all(b",")?;
        }
        self.indent(w)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if let Some(Frame::Object { keys: true }) = self.frames.pop() {
            self.indent(w)?;
        }
        w.write_all(b"}")
    }
}

#[cfg(test)]
mod tests {
    /// The layout of the module docs on every kind of nesting, and a round trip through a
    /// JSON reader to the same value.
    #[test]
    fn arrays_of_scalars_sit_on_one_line_and_the_json_reads_back() {
        let v = serde_json::json!({
            "a": [1.5, 2, null, "x"],
            "b": [{"c": [], "d": {}}, [3, 4], [5]],
            "e": {"f": true},
            "g": []
        });
        let text = super::to_string(&v).unwrap();
        let want = "{\n  \"a\": [1.5, 2, null, \"x\"],\n  \"b\": [\n    {\n      \"c\": [],\n      \"d\": {}\n    },\n    [3, 4],\n    [5]\n  ],\n  \"e\": {\n    \"f\": true\n  },\n  \"g\": []\n}\n";
        assert_eq!(text, want);
        assert_eq!(serde_json::from_str::<serde_json::Value>(&text).unwrap(), v);
    }
}
