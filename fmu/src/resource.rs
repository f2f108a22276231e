//! The resource location an importer passes at instantiation.
//!
//! This FMU ships no resources (the model is compiled in), so the location is only recorded
//! and reported; but importers pass it in every form the standards allow, and none of them may
//! make instantiation fail: FMI 2.0 gives a URI (`file:///C:/a%20b/resources`,
//! `file:/tmp/x`, `file://localhost/tmp/x`, or NULL), FMI 3.0 a native path (or NULL).

use std::path::PathBuf;

/// What the importer told us.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ResourceLocation {
    /// NULL was passed.
    Absent,
    /// A local directory.
    Local(PathBuf),
    /// A URI that does not name a local file (another scheme or host); kept as given.
    Remote(String),
}

/// Decode `%XX` escapes (RFC 3986). `None` for a malformed escape or non-UTF-8 result.
pub fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Interpret an FMI 2.0 `fmuResourceLocation` URI.
pub fn from_fmi2_uri(uri: Option<&str>) -> Result<ResourceLocation, String> {
    let Some(uri) = uri else {
        return Ok(ResourceLocation::Absent);
    };
    let Some(rest) = uri.strip_prefix("file:") else {
        return Ok(ResourceLocation::Remote(uri.to_owned()));
    };
    // file:///p, file://localhost/p, file:/p (RFC 8089 allows all three).
    let path = if let Some(after) = rest.strip_prefix("//") {
        match after.find('/') {
            Some(0) => after,
            Some(i) if after[..i].eq_ignore_ascii_case("localhost") => &after[i..],
            _ => return Ok(ResourceLocation::Remote(uri.to_owned())),
        }
    } else {
        rest
    };
    let decoded = percent_decode(path)
        .ok_or_else(|| format!("resource location \"{uri}\" has a malformed %-escape"))?;
    Ok(ResourceLocation::Local(PathBuf::from(decoded)))
}

/// Interpret an FMI 3.0 `resourcePath` (a native path).
pub fn from_fmi3_path(path: Option<&str>) -> ResourceLocation {
    match path {
        None => ResourceLocation::Absent,
        Some(p) => ResourceLocation::Local(PathBuf::from(p)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn local(p: &str) -> ResourceLocation {
        ResourceLocation::Local(PathBuf::from(p))
    }

    #[test]
    fn every_file_uri_form_is_understood() {
        assert_eq!(from_fmi2_uri(None).unwrap(), ResourceLocation::Absent);
        assert_eq!(
            from_fmi2_uri(Some("file:///tmp/r")).unwrap(),
            local("/tmp/r")
        );
        assert_eq!(from_fmi2_uri(Some("file:/tmp/r")).unwrap(), local("/tmp/r"));
        assert_eq!(
            from_fmi2_uri(Some("file://localhost/tmp/r")).unwrap(),
            local("/tmp/r")
        );
        assert_eq!(
            from_fmi2_uri(Some("file:///tmp/a%20b/%C3%A9t%C3%A9")).unwrap(),
            local("/tmp/a b/été")
        );
        assert_eq!(
            from_fmi2_uri(Some("http://example.invalid/r")).unwrap(),
            ResourceLocation::Remote("http://example.invalid/r".into())
        );
        assert_eq!(
            from_fmi2_uri(Some("file://host/r")).unwrap(),
            ResourceLocation::Remote("file://host/r".into())
        );
    }

    #[test]
    fn malformed_escapes_are_reported() {
        assert!(from_fmi2_uri(Some("file:///a%2")).is_err());
        assert!(from_fmi2_uri(Some("file:///a%zz")).is_err());
        assert!(percent_decode("%ff").is_none());
    }
}
