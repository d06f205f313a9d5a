//! Reading a case's force output: which function object (`postProcessing/<fo>/`), which file
//! family (ESI `force.dat` + `moment.dat`, Foundation `forces.dat`), its segments stitched,
//! and the ESI force and moment histories joined side by side. A case on disk is read through
//! a [`Confined`] tree: no link is followed, nothing outside the case is opened.

use std::path::{Component, Path, PathBuf};

use super::coverage::RunTimes;
use super::parse::Request;
use super::stitch::{self, History};
use super::tree::{Confined, Tree, time_dirs};
use super::{ForceError, ForceQuery};

/// Force file families, by the file stem OpenFOAM uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    /// ESI: `force.dat` + `moment.dat`.
    Esi,
    /// Foundation: `forces.dat` (forces and moments in one file).
    Foundation,
}

/// Read the total force history (N, `Fx Fy Fz`; with `moments`, also `Mx My Mz` in N·m) of a
/// case on disk: `case_dir/postProcessing/<fo>/<time>/{force,moment,forces}[_<t>].dat`,
/// stitched over restarts.
pub fn read_case(case_dir: &Path, query: &ForceQuery) -> Result<History, ForceError> {
    let tree = Confined::new(case_dir);
    // Foundation 2.1 wrote `<case>/<fo>/<time>/` without `postProcessing/`.
    let pp = case_dir.join("postProcessing");
    let pp = if tree.metadata(&pp)?.is_some() {
        pp
    } else {
        case_dir.to_path_buf()
    };
    read_output(&tree, &pp, query)
}

/// The force history a run needs from `case_dir` ([`RunTimes::query`]: up to the run's end
/// time), checked to cover every phase of the run without a gap ([`RunTimes::check`]).
pub fn read_run(case_dir: &Path, run: &RunTimes) -> Result<History, ForceError> {
    let history = read_case(case_dir, &run.query())?;
    run.check(&history)?;
    Ok(history)
}

/// Read the force history of the function object under `pp` (a `postProcessing/`
/// directory of `tree`) that `query` names, or of the only one with force output.
pub fn read_output<T: Tree>(
    tree: &T,
    pp: &Path,
    query: &ForceQuery,
) -> Result<History, ForceError> {
    let (fo_dir, family) = find_function_object(tree, pp, query.function_object.as_deref())?;
    let request = |force: bool, moment: bool| Request {
        force,
        moment,
        coefficients: vec![],
        until: query.until,
        row_limit: query.row_limit,
    };
    match family {
        Family::Foundation => {
            stitch::stitch(tree, &fo_dir, "forces", &request(true, query.moments))
        }
        Family::Esi => {
            let force = stitch::stitch(tree, &fo_dir, "force", &request(true, false))?;
            if !query.moments {
                return Ok(force);
            }
            let moment = stitch::stitch(tree, &fo_dir, "moment", &request(false, true))?;
            join(force, moment, &fo_dir)
        }
    }
}

/// Join the force and moment histories of an ESI case (same rows, columns side by side).
fn join(force: History, moment: History, fo_dir: &Path) -> Result<History, ForceError> {
    let n = force.time.len().min(moment.time.len());
    for row in 0..force.time.len().max(moment.time.len()) {
        let tf = force.time.get(row).copied().unwrap_or(f64::NAN);
        let tm = moment.time.get(row).copied().unwrap_or(f64::NAN);
        // Both files get their time from the same `Time::timeName`, so the text is identical.
        if !(tf == tm || (tf - tm).abs() <= 1e-9 * tf.abs().max(1.0)) || row >= n {
            return Err(ForceError::Misaligned {
                force: fo_dir.join("force.dat"),
                moment: fo_dir.join("moment.dat"),
                row,
                t_force: tf,
                t_moment: tm,
            });
        }
    }
    let wf = force.columns.len();
    let wm = moment.columns.len();
    let mut values = Vec::with_capacity(n * (wf + wm));
    for row in 0..n {
        values.extend_from_slice(force.row(row));
        values.extend_from_slice(moment.row(row));
    }
    let mut columns = force.columns;
    columns.extend(moment.columns);
    let mut segments = force.segments;
    segments.extend(moment.segments);
    let mut warnings = force.warnings;
    warnings.extend(moment.warnings);
    Ok(History {
        columns,
        time: force.time,
        values,
        segments,
        warnings,
    })
}

/// The file family of a function-object directory, from the first force file found in its
/// time directories.
fn family_of<T: Tree>(tree: &T, fo_dir: &Path) -> Result<Option<Family>, ForceError> {
    for (_, dir) in time_dirs(tree, fo_dir)? {
        for (name, _) in tree.entries(&dir)? {
            let Some(name) = name.to_str() else { continue };
            if stitch::suffix_of(name, "forces").is_some() {
                return Ok(Some(Family::Foundation));
            }
            if stitch::suffix_of(name, "force").is_some() {
                return Ok(Some(Family::Esi));
            }
        }
    }
    Ok(None)
}

/// The function-object directory under `pp` named `name`, or else the only one with force
/// output, and its file family.
fn find_function_object<T: Tree>(
    tree: &T,
    pp: &Path,
    name: Option<&str>,
) -> Result<(PathBuf, Family), ForceError> {
    if let Some(name) = name {
        let mut parts = Path::new(name).components();
        if !matches!(
            (parts.next(), parts.next()),
            (Some(Component::Normal(_)), None)
        ) {
            return Err(ForceError::Input(format!(
                "function object `{name}`: expected the name of a directory of {}",
                pp.display()
            )));
        }
        let dir = pp.join(name);
        return match family_of(tree, &dir)? {
            Some(f) => Ok((dir, f)),
            None => Err(ForceError::NotFound {
                path: dir,
                what: "no <time>/force.dat (ESI) or <time>/forces.dat (Foundation) here".into(),
            }),
        };
    }
    let mut found = Vec::new();
    let mut names: Vec<PathBuf> = tree
        .entries(pp)?
        .into_iter()
        .filter(|(_, is_dir)| *is_dir)
        .map(|(name, _)| pp.join(name))
        .collect();
    names.sort();
    for dir in names {
        if let Some(f) = family_of(tree, &dir)? {
            found.push((dir, f));
        }
    }
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(ForceError::NotFound {
            path: pp.to_path_buf(),
            what: "no function object with <time>/force.dat or <time>/forces.dat".into(),
        }),
        _ => Err(ForceError::NotFound {
            path: pp.to_path_buf(),
            what: format!(
                "several function objects have force output ({}); name one",
                found
                    .iter()
                    .filter_map(|(d, _)| d.file_name().map(|n| n.to_string_lossy().into_owned()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }),
    }
}
