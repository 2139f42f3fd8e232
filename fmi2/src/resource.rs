//! `fmuResourceLocation` → a directory path. Importers pass `file:///abs/path`, `file:////abs/path`,
//! `file://localhost/abs/path` or `file:/abs/path`, percent-encoded, or NULL.

use std::path::PathBuf;

/// The local directory a `file:` URI names, or `None` for another scheme, a remote host or an
/// invalid percent escape.
pub fn resource_dir_from_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        if after.starts_with('/') {
            after
        } else if let Some(p) = after.strip_prefix("localhost/") {
            return decode(&format!("/{p}"));
        } else {
            return None;
        }
    } else if rest.starts_with('/') {
        rest
    } else {
        return None;
    };
    // Collapse the extra leading slashes of file:////path.
    decode(&format!("/{}", path.trim_start_matches('/')))
}

fn decode(s: &str) -> Option<PathBuf> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Some(PathBuf::from(std::ffi::OsString::from_vec(out)))
    }
    #[cfg(not(unix))]
    {
        String::from_utf8(out).ok().map(PathBuf::from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_importers_use() {
        let p = Some(PathBuf::from("/tmp/my fmu/resources"));
        assert_eq!(resource_dir_from_uri("file:///tmp/my%20fmu/resources"), p);
        assert_eq!(resource_dir_from_uri("file:////tmp/my%20fmu/resources"), p);
        assert_eq!(
            resource_dir_from_uri("file://localhost/tmp/my%20fmu/resources"),
            p
        );
        assert_eq!(resource_dir_from_uri("file:/tmp/my%20fmu/resources"), p);
        assert_eq!(resource_dir_from_uri("http://example.org/r"), None);
        assert_eq!(resource_dir_from_uri("file://server/share"), None);
        assert_eq!(resource_dir_from_uri("file:///bad%2"), None);
        assert_eq!(resource_dir_from_uri("file:///bad%zz"), None);
    }
}
