//! Settings of case-file keys over a case's text (the command line's `--set`, Python's
//! `Case.replace`): `time.end = 0.5`, `geometry.fluid[0].max = [0.25, 0.4]`.

use super::{shown, tables, Case, CaseFile, Preset, SchemeOptions};
use crate::error::CaseError;
use std::path::{Path, PathBuf};

/// `KEY=VALUE` as a dotted key and a TOML value (`0.5`, `true`, `"text"`, `[1, 2]`, `{ kind = "fixed" }`);
/// a value that is not TOML is taken as a string (`scheme.preset=book`).
pub fn parse_override(text: &str) -> Result<(String, toml::Value), CaseError> {
    let (key, value) = text.split_once('=').ok_or_else(|| {
        CaseError::invalid("--set", text, "expected KEY=VALUE, e.g. time.end=0.5")
    })?;
    let key = key.trim();
    if key.is_empty() {
        return Err(CaseError::invalid("--set", text, "the key is empty"));
    }
    let value = value.trim();
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_owned()));
    Ok((key.to_owned(), parsed))
}

/// `text` with each dotted key set to its value, resolved as a case named `name`. When the
/// merged text does not parse, the error names the key whose value alone breaks a file that
/// parses without it; a file that does not parse on its own gets its own error, with its own
/// line numbers.
pub(super) fn with_overrides<K: AsRef<str>>(
    text: &str,
    name: &str,
    folder: &Path,
    overrides: &[(K, toml::Value)],
) -> Result<Case, CaseError> {
    let base: toml::Table = toml::from_str(text).map_err(|e| CaseError::Parse {
        path: PathBuf::from(name),
        message: e.to_string(),
    })?;
    let merged = merged_text(&base, overrides, name)?;
    match Case::from_toml(&merged, name, folder) {
        Err(CaseError::Parse { path, message }) => Err(match toml::from_str::<CaseFile>(text) {
            Err(own) => CaseError::Parse {
                path,
                message: own.to_string(),
            },
            Ok(_) => {
                blame_override(&base, overrides, name).unwrap_or(CaseError::Parse { path, message })
            }
        }),
        resolved => resolved,
    }
}

/// One step of a setting's key: a table's key, or the index of an array's entry (`[0]`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// The steps of `key`: dotted keys, each followed by any number of indices from 0
/// (`geometry.fluid[0].max[1]`); `None` when it is not of that form.
fn steps(key: &str) -> Option<Vec<Step<'_>>> {
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return None;
        }
        steps.push(Step::Key(name));
        while !rest.is_empty() {
            let (index, tail) = rest.strip_prefix('[')?.split_once(']')?;
            if !index.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            steps.push(Step::Index(index.parse().ok()?));
            rest = tail;
        }
    }
    Some(steps)
}

/// `steps` written as a key again (`geometry.tank[0]`).
fn written(steps: &[Step]) -> String {
    steps
        .iter()
        .enumerate()
        .fold(String::new(), |text, (k, step)| match step {
            Step::Key(name) if k == 0 => text + name,
            Step::Key(name) => format!("{text}.{name}"),
            Step::Index(i) => format!("{text}[{i}]"),
        })
}

/// `root` with the value at `steps` replaced by `value`: missing tables and arrays on the way are
/// created, an index names an entry or, at the array's length, adds one. The error is the reason,
/// naming the part of the key that fails.
fn set(root: &mut toml::Value, steps: &[Step], value: toml::Value) -> Result<(), String> {
    let (last, parents) = steps.split_last().expect("a key has a step");
    let mut at = root;
    for (k, &step) in parents.iter().enumerate() {
        at = match (step, at) {
            (Step::Key(name), toml::Value::Table(table)) => {
                table.entry(name).or_insert_with(|| match steps[k + 1] {
                    Step::Index(_) => toml::Value::Array(Vec::new()),
                    Step::Key(_) => toml::Value::Table(toml::Table::new()),
                })
            }
            (Step::Index(i), toml::Value::Array(items)) => entry(items, i, &steps[..k])?,
            (step, at) => return Err(not_reached(&steps[..k], step, at, &steps[k + 1..])),
        };
    }
    match (*last, at) {
        (Step::Key(name), toml::Value::Table(table)) => {
            table.insert(name.to_owned(), value);
        }
        (Step::Index(i), toml::Value::Array(items)) => *entry(items, i, parents)? = value,
        (step, at) => return Err(not_reached(parents, step, at, &[])),
    }
    Ok(())
}

/// Entry `i` of `items`, the array at `array`: an existing one, or at `i` = the length a new empty
/// table appended.
fn entry<'a>(
    items: &'a mut Vec<toml::Value>,
    i: usize,
    array: &[Step],
) -> Result<&'a mut toml::Value, String> {
    let count = items.len();
    if i == count {
        items.push(toml::Value::Table(toml::Table::new()));
    }
    items.get_mut(i).ok_or_else(|| {
        let path = written(array);
        let entries = if count == 1 { "entry" } else { "entries" };
        format!("`{path}` has {count} {entries}, indexed from 0: [{count}] adds one")
    })
}

/// The reason `step` cannot be taken from the value `at` found at `path` (with `rest` after it).
fn not_reached(path: &[Step], step: Step, at: &toml::Value, rest: &[Step]) -> String {
    let path = written(path);
    match (step, at) {
        (Step::Key(name), toml::Value::Array(items)) if items.iter().all(toml::Value::is_table) => {
            let mut inside = vec![Step::Key(name)];
            inside.extend_from_slice(rest);
            format!(
                "`{path}` is an array of tables ([[{path}]]): name an entry by its index \
                 (`{path}[0].{}`) or replace it whole (`{path} = [{{ … }}, …]`)",
                written(&inside)
            )
        }
        (Step::Key(_), _) => format!("`{path}` is not a table"),
        (Step::Index(_), _) => format!("`{path}` is not an array"),
    }
}

/// `base` with each dotted key set to its value, as TOML text.
fn merged_text<K: AsRef<str>>(
    base: &toml::Table,
    overrides: &[(K, toml::Value)],
    name: &str,
) -> Result<String, CaseError> {
    let unseeded = merged(base, overrides, None)?;
    let root = match preset_named(&unseeded) {
        Some(preset) => merged(base, overrides, Some(preset))?,
        None => unseeded,
    };
    toml::to_string(&root)
        .map_err(|e| CaseError::invalid("case", name, format!("cannot write the case back: {e}")))
}

/// `base` with each dotted key set to its value; with `seed`, a scheme table a key reaches into
/// that `base` leaves out starts as that preset's ([`seed_from_preset`]).
fn merged<K: AsRef<str>>(
    base: &toml::Table,
    overrides: &[(K, toml::Value)],
    seed: Option<Preset>,
) -> Result<toml::Value, CaseError> {
    let mut root = toml::Value::Table(base.clone());
    for (key, value) in overrides {
        let key = key.as_ref();
        let steps = steps(key).ok_or_else(|| {
            refused(
                key,
                value,
                "is not a case-file key: dotted names, an array's entry by its index from 0 \
                 (`geometry.fluid[0].max`)",
            )
        })?;
        if let Some(preset) = seed {
            seed_from_preset(&mut root, &steps, preset);
        }
        set(&mut root, &steps, value.clone()).map_err(|reason| refused(key, value, reason))?;
    }
    Ok(root)
}

/// The preset a case's text names (`scheme.preset`, the default where it names none); `None`
/// when its value is not a preset (resolving the case refuses it).
fn preset_named(root: &toml::Value) -> Option<Preset> {
    match root.get("scheme").and_then(|s| s.get("preset")) {
        None => Some(Preset::default()),
        Some(name) => name.clone().try_into().ok(),
    }
}

/// A setting inside one of the scheme's tables that the text leaves out
/// (`scheme.artificial_viscosity.alpha` in a case that takes its preset's) starts from `preset`'s
/// table, the one `mps check` prints, so that it changes that key alone. Setting a table's `kind`
/// picks another option, whose table starts empty.
fn seed_from_preset(root: &mut toml::Value, steps: &[Step], preset: Preset) {
    let [Step::Key("scheme"), Step::Key(option), next, ..] = *steps else {
        return;
    };
    let scheme = root.get("scheme");
    if next == Step::Key("kind") || scheme.is_some_and(|s| !s.is_table() || s.get(option).is_some())
    {
        return;
    }
    let table = tables::scheme_table(&SchemeOptions::preset(preset), preset);
    let (Some(seed @ toml::Value::Table(_)), Some(root)) = (table.get(option), root.as_table_mut())
    else {
        return;
    };
    let scheme = root
        .entry("scheme")
        .or_insert_with(|| toml::Table::new().into());
    if let Some(scheme) = scheme.as_table_mut() {
        scheme.insert(option.to_owned(), seed.clone());
    }
}

/// The first override that alone makes `base` (a file that parses) fail to parse, as an error
/// naming its key and value with the parser's reason (without the line of the merged text,
/// which is not the user's).
fn blame_override<K: AsRef<str>>(
    base: &toml::Table,
    overrides: &[(K, toml::Value)],
    name: &str,
) -> Option<CaseError> {
    overrides.iter().find_map(|(key, value)| {
        let alone = merged_text(base, &[(key.as_ref(), value.clone())], name).ok()?;
        let error = toml::from_str::<CaseFile>(&alone).err()?;
        Some(refused(key.as_ref(), value, error.message().trim()))
    })
}

/// The error refusing the setting `key = value`.
fn refused(key: &str, value: &toml::Value, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        key: key.to_owned(),
        value: shown(value),
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Value {
        toml::Value::Table(toml::from_str(text).unwrap())
    }

    fn setting(text: &str, key: &str, value: toml::Value) -> Result<toml::Value, String> {
        let mut root = table(text);
        set(&mut root, &steps(key).ok_or("no steps")?, value)?;
        Ok(root)
    }

    #[test]
    fn keys_are_read_as_dotted_names_and_indices() {
        use Step::{Index, Key};
        assert_eq!(
            steps("geometry.fluid[0].max[12]"),
            Some(vec![
                Key("geometry"),
                Key("fluid"),
                Index(0),
                Key("max"),
                Index(12)
            ])
        );
        assert_eq!(steps("time.end"), Some(vec![Key("time"), Key("end")]));
        for bad in [
            "", "time.", ".end", "[0]", "tank[", "tank[]", "tank[-1]", "tank[+1]", "tank[0]x",
        ] {
            assert_eq!(steps(bad), None, "{bad}");
        }
        let key = "geometry.fluid[0].max[1]";
        assert_eq!(written(&steps(key).unwrap()), key);
    }

    #[test]
    fn an_index_sets_one_entry_of_an_array_or_adds_one() {
        let text = "[[tank]]\nmax = [1.0, 0.6]\n[[tank]]\nmax = [2.0, 0.6]\n";
        let one = toml::Value::Float(0.4);
        let set_one = setting(text, "tank[1].max[1]", one.clone()).unwrap();
        assert_eq!(
            set_one,
            table("[[tank]]\nmax = [1.0, 0.6]\n[[tank]]\nmax = [2.0, 0.4]\n")
        );
        let whole = setting(text, "tank[0]", table("max = [3.0, 1.0]")).unwrap();
        assert_eq!(
            whole,
            table("[[tank]]\nmax = [3.0, 1.0]\n[[tank]]\nmax = [2.0, 0.6]\n")
        );
        let created = setting(text, "time.step.dt", one.clone()).unwrap();
        assert_eq!(created["time"]["step"]["dt"], one);
        // An index at the array's length adds an entry, into a missing array too.
        let added = setting(text, "tank[2].max", one.clone()).unwrap();
        assert_eq!(added["tank"][2], table("max = 0.4"));
        let appended = setting(text, "tank[0].max[2]", one.clone()).unwrap();
        assert_eq!(
            appended["tank"][0]["max"],
            toml::Value::try_from([1.0, 0.6, 0.4]).unwrap()
        );
        let new_array = setting(text, "fluid[0].max", one.clone()).unwrap();
        assert_eq!(new_array["fluid"], table("[[fluid]]\nmax = 0.4")["fluid"]);

        let reason = |key: &str| setting(text, key, one.clone()).unwrap_err();
        assert_eq!(
            reason("tank[3].max"),
            "`tank` has 2 entries, indexed from 0: [2] adds one"
        );
        assert_eq!(
            reason("tank[0].max[5]"),
            "`tank[0].max` has 2 entries, indexed from 0: [2] adds one"
        );
        assert_eq!(
            reason("fluid[1].max"),
            "`fluid` has 0 entries, indexed from 0: [0] adds one"
        );
        assert_eq!(reason("tank[0].max.x"), "`tank[0].max` is not a table");
        assert_eq!(
            reason("tank[0].max[0][0]"),
            "`tank[0].max[0]` is not an array"
        );
        assert_eq!(
            reason("tank[0].max[0].x"),
            "`tank[0].max[0]` is not a table"
        );
        assert_eq!(
            reason("tank.max[1]"),
            "`tank` is an array of tables ([[tank]]): name an entry by its index \
             (`tank[0].max[1]`) or replace it whole (`tank = [{ … }, …]`)"
        );
    }
}
