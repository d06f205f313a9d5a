//! Which OpenFOAM is installed (fork and version), for stage fingerprints: parsed from the
//! `Using:` / `Build:` lines that every application prints with `-help`.

use std::process::Command;

/// Fork and version from `-help` output, e.g. `openfoam.com 1912, build (patch=200626)` from
/// `Using: OpenFOAM- (1912) - visit www.openfoam.com` and `Build:  (patch=200626)`, or
/// `openfoam.org 11, build 11-5c8e1b8e5b0a` from `Using: OpenFOAM-11 (see https://openfoam.org)`.
pub fn parse_version(help: &str) -> Option<String> {
    let using = help
        .lines()
        .find_map(|l| l.trim().strip_prefix("Using:"))?
        .trim();
    let fork = if using.contains("openfoam.com") {
        "openfoam.com"
    } else if using.contains("openfoam.org") {
        "openfoam.org"
    } else {
        "openfoam"
    };
    // `OpenFOAM-<v>` (may be empty) then an optional `(<api>)`.
    let named = using
        .strip_prefix("OpenFOAM-")
        .and_then(|r| r.split_whitespace().next())
        .filter(|v| !v.starts_with('('))
        .unwrap_or("");
    let api = using
        .split_once('(')
        .and_then(|(_, r)| r.split_once(')'))
        .map(|(a, _)| a.trim())
        .filter(|a| a.chars().all(|c| c.is_ascii_digit()) && !a.is_empty());
    let version = match (named, api) {
        ("", Some(a)) => a.to_string(),
        (n, _) if !n.is_empty() => n.to_string(),
        _ => "unknown".to_string(),
    };
    let build = help
        .lines()
        .find_map(|l| l.trim().strip_prefix("Build:"))
        .map(|b| b.trim().to_string())
        .filter(|b| !b.is_empty());
    Some(match build {
        Some(b) => format!("{fork} {version}, build {b}"),
        None => format!("{fork} {version}"),
    })
}

/// Run `app -help` (e.g. `foamDictionary`) with exactly `env` and parse its version; `None`
/// when OpenFOAM is absent or prints no `Using:` line.
pub fn detect_version(app: &str, env: &[(String, String)]) -> Option<String> {
    let out = Command::new(app)
        .arg("-help")
        .env_clear()
        .envs(env.iter().map(|(k, v)| (k, v)))
        .output()
        .ok()?;
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    parse_version(&text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn esi_and_foundation_banners() {
        let esi = "Usage: foamDictionary [OPTIONS] <dict>\nUsing: OpenFOAM- (1912) - visit www.openfoam.com\nBuild:  (patch=200626)\n";
        assert_eq!(
            parse_version(esi).unwrap(),
            "openfoam.com 1912, build (patch=200626)"
        );
        let esi2 = "Using: OpenFOAM-v2312 (2312) - visit www.openfoam.com\nBuild: _abc-20231220 (patch=240220)\n";
        assert_eq!(
            parse_version(esi2).unwrap(),
            "openfoam.com v2312, build _abc-20231220 (patch=240220)"
        );
        let org = "Using: OpenFOAM-11 (see https://openfoam.org)\nBuild: 11-5c8e1b8e5b0a\n";
        assert_eq!(
            parse_version(org).unwrap(),
            "openfoam.org 11, build 11-5c8e1b8e5b0a"
        );
        assert_eq!(parse_version("no banner"), None);
    }
}
