//! `fmuResourceLocation` → a directory path. Importers pass `file:///abs/path`, `file:////abs/path`,
//! `file://localhost/abs/path` or `file:/abs/path`, percent-encoded, or NULL. On Windows they pass
//! `file:///C:/dir` (RFC 8089 §E.2: the drive letter after the empty authority) and, for a share,
//! `file://server/share/dir` or `file:////server/share/dir` (UNC `\\server\share\dir`).

use std::path::PathBuf;

/// The local directory a `file:` URI names, or `None` for another scheme, a remote host (a share on
/// Windows is not remote) or an invalid percent escape.
pub fn resource_dir_from_uri(uri: &str) -> Option<PathBuf> {
    let bytes = local_path(uri, cfg!(windows))?;
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
    }
    #[cfg(not(unix))]
    {
        String::from_utf8(bytes).ok().map(PathBuf::from)
    }
}

/// The path a `file:` URI names, decoded, in the path syntax of Windows (`windows`) or POSIX. Separate
/// from the platform so that both syntaxes are tested on every host.
fn local_path(uri: &str, windows: bool) -> Option<Vec<u8>> {
    let scheme = uri.get(..5)?;
    if !scheme.eq_ignore_ascii_case("file:") {
        return None;
    }
    let rest = &uri[5..];
    let path = if let Some(after) = rest.strip_prefix("//") {
        if let Some(unc) = after.strip_prefix("//").filter(|_| windows) {
            // file:////server/share: the UNC path written as a path (what some importers pass).
            return decode(unc).map(|share| unc_path(&share));
        } else if after.starts_with('/') {
            after.to_owned()
        } else {
            let (host, tail) = after.split_once('/').unwrap_or((after, ""));
            if host.is_empty() || host.eq_ignore_ascii_case("localhost") {
                format!("/{tail}")
            } else if windows {
                return decode(after).map(|share| unc_path(&share));
            } else {
                return None;
            }
        }
    } else if rest.starts_with('/') {
        rest.to_owned()
    } else {
        return None;
    };
    // Collapse the extra leading slashes of file:////path.
    let decoded = decode(&format!("/{}", path.trim_start_matches('/')))?;
    if !windows {
        return Some(decoded);
    }
    // "/C:/dir" (or the old "/C|/dir") → "C:\dir".
    let drive = decoded.len() >= 3
        && decoded[1].is_ascii_alphabetic()
        && (decoded[2] == b':' || decoded[2] == b'|')
        && decoded.get(3).is_none_or(|&b| b == b'/');
    let mut out = if drive {
        let mut d = decoded[1..].to_vec();
        d[1] = b':';
        d
    } else {
        decoded
    };
    backslashes(&mut out);
    Some(out)
}

/// `server/share/dir` → `\\server\share\dir`.
fn unc_path(share: &[u8]) -> Vec<u8> {
    let mut out = b"\\\\".to_vec();
    out.extend_from_slice(share.strip_prefix(b"/").unwrap_or(share));
    backslashes(&mut out);
    out
}

fn backslashes(path: &mut [u8]) {
    for b in path.iter_mut().filter(|b| **b == b'/') {
        *b = b'\\';
    }
}

fn decode(s: &str) -> Option<Vec<u8>> {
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
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn posix(uri: &str) -> Option<String> {
        local_path(uri, false).map(|p| String::from_utf8(p).unwrap())
    }

    fn windows(uri: &str) -> Option<String> {
        local_path(uri, true).map(|p| String::from_utf8(p).unwrap())
    }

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
        assert_eq!(resource_dir_from_uri("file:///bad%2"), None);
        assert_eq!(resource_dir_from_uri("file:///bad%zz"), None);
    }

    #[test]
    fn posix_paths() {
        assert_eq!(posix("FILE:///tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(posix("file://server/share"), None, "a remote host");
        // A drive letter means nothing on POSIX: it stays a path component.
        assert_eq!(posix("file:///C:/x").as_deref(), Some("/C:/x"));
    }

    /// RFC 8089 Appendix E.2 (drive letters) and E.3 (UNC), the forms fmpy (`Path.as_uri()`), FMIL and
    /// OMSimulator pass on Windows.
    #[test]
    fn windows_drive_letters() {
        assert_eq!(windows("file:///C:/x").as_deref(), Some("C:\\x"));
        assert_eq!(
            windows("file:///C:/Users/A%20B/AppData/Local/Temp/fmu/resources").as_deref(),
            Some("C:\\Users\\A B\\AppData\\Local\\Temp\\fmu\\resources")
        );
        assert_eq!(windows("file:/D:/r").as_deref(), Some("D:\\r"));
        assert_eq!(windows("file://localhost/c:/r").as_deref(), Some("c:\\r"));
        assert_eq!(windows("file:///C|/old").as_deref(), Some("C:\\old"));
        assert_eq!(windows("file:///C:").as_deref(), Some("C:"));
        assert_eq!(windows("file:///C%3A/enc").as_deref(), Some("C:\\enc"));
        // No drive: the root of the current drive.
        assert_eq!(windows("file:///tmp/r").as_deref(), Some("\\tmp\\r"));
    }

    #[test]
    fn windows_unc_shares() {
        assert_eq!(
            windows("file://server/share/fmu%20x/resources").as_deref(),
            Some("\\\\server\\share\\fmu x\\resources")
        );
        assert_eq!(
            windows("file:////server/share/r").as_deref(),
            Some("\\\\server\\share\\r")
        );
        assert_eq!(windows("file://server/share/bad%zz"), None);
        assert_eq!(windows("https://server/share"), None);
    }
}
