//! The gait keyframe database and its JSON file format.
//!
//! The file (`gait/data/keyframes.json`, built by `cargo run -p gait --example
//! build_keyframes`, see [`crate::convert`]) is one JSON object:
//!
//! ```text
//! {
//!   "format": "scanwalk-gait-keyframes", "version": 1,
//!   "description": "…", "license": "CC-BY-SA-4.0", "sources": [ {name, citation, origin, license, used_for} ],
//!   "conventions": [ "…", … ],            // human-readable: phases, signs, units
//!   "units": {"angle": "degree", "velocity": "degree per unit step phase",
//!             "acceleration": "degree per unit step phase squared"},
//!   "subjects": [ {
//!     "id": "…", "description": "…",
//!     "population": "adult" | "older" | "child",  // the age group it serves (optional)
//!     "normative_source": "data/gait/…",          // its joint angles' source file (optional)
//!     "body": null | { BodyDimensions of dhm },   // the subject's body, where known
//!     "speeds": [ {
//!       "speed": "VerySlow" | "Slow" | "Free" | "Fast" | "VeryFast",
//!       "timing": {"walk_ratio_m_per_step_per_min": …, "reference_leg_length_m": …},
//!       "phases": [0.0, 0.04, …, 1.0],         // step phase φ of each keyframe
//!       "right_swing": { "<channel>": {"angle": […], "velocity": […], "acceleration": […]}, … },
//!       "left_swing":  { … }                   // F_r and F_l
//!     } ]
//!   } ]
//! }
//! ```
//!
//! Channels are named as [`Channel::name`]: the `dhm` DOF names (`hip_r_flexion`, …) and
//! `pelvis_tilt`, `pelvis_obliquity`, `pelvis_rotation`; each array has one value per phase.
//! A channel left out is zero throughout; an unknown channel name is an error. Keyframe `i`
//! of a side is column `i` of its arrays.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use dhm::{AgeGroup, BodyDimensions, Side};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::keyframes::KeyframeTrack;
use crate::source::{check_phase, Channel, GaitSource, GaitTiming, Keyframe, Speed};

/// The value of the `format` field.
pub const FORMAT: &str = "scanwalk-gait-keyframes";
/// The file format version this crate reads and writes.
pub const VERSION: u32 = 1;

/// The bundled database text (`gait/data/keyframes.json`).
pub const BUNDLED_JSON: &str = include_str!("../data/keyframes.json");

/// Where a part of the data comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attribution {
    /// Short name.
    pub name: String,
    /// Bibliographic citation.
    pub citation: String,
    /// Where the file was taken from (package, path).
    pub origin: String,
    /// Licence of the source.
    pub license: String,
    /// Which channels derive from it.
    pub used_for: String,
}

/// Units of the file's numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Units {
    /// `"degree"`.
    pub angle: String,
    /// `"degree per unit step phase"`.
    pub velocity: String,
    /// `"degree per unit step phase squared"`.
    pub acceleration: String,
}

impl Default for Units {
    fn default() -> Units {
        Units {
            angle: "degree".into(),
            velocity: "degree per unit step phase".into(),
            acceleration: "degree per unit step phase squared".into(),
        }
    }
}

/// One channel over the keyframes of a side, in file units (degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelFile {
    /// Angles, degrees.
    pub angle: Vec<f64>,
    /// dθ/dφ, degrees per unit phase.
    pub velocity: Vec<f64>,
    /// d²θ/dφ², degrees per unit phase².
    pub acceleration: Vec<f64>,
}

/// The keyframes of one speed, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedFile {
    /// The speed class.
    pub speed: Speed,
    /// Step timing.
    pub timing: GaitTiming,
    /// Step phase of each keyframe, from 0 to 1.
    pub phases: Vec<f64>,
    /// F_r: channel name → values.
    pub right_swing: BTreeMap<String, ChannelFile>,
    /// F_l: channel name → values.
    pub left_swing: BTreeMap<String, ChannelFile>,
}

/// One subject, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubjectFile {
    /// Identifier.
    pub id: String,
    /// What the subject is.
    pub description: String,
    /// The age group whose walkers use this subject ([`KeyframeDatabase::subject_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<AgeGroup>,
    /// The normative file the pelvis and leg angles were built from, relative to the
    /// repository (what `tests/gait_fidelity.rs` compares the walk with).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normative_source: Option<String>,
    /// Body dimensions of the subject, where known (`null` for a normative mean).
    pub body: Option<BodyDimensions>,
    /// Keyframes per speed.
    pub speeds: Vec<SpeedFile>,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DatabaseFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// What the database is.
    pub description: String,
    /// Licence of the data.
    pub license: String,
    /// Sources and their licences.
    pub sources: Vec<Attribution>,
    /// Conventions, one statement per entry.
    pub conventions: Vec<String>,
    /// Units of the numbers.
    pub units: Units,
    /// The subjects.
    pub subjects: Vec<SubjectFile>,
}

/// The keyframes of one speed: F_r and F_l with their timing.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedKeyframes {
    /// Step timing.
    pub timing: GaitTiming,
    /// F_r (right leg swinging).
    pub right_swing: KeyframeTrack,
    /// F_l (left leg swinging).
    pub left_swing: KeyframeTrack,
}

impl SpeedKeyframes {
    /// The track of the `swing` side.
    pub fn track(&self, swing: Side) -> &KeyframeTrack {
        match swing {
            Side::Right => &self.right_swing,
            Side::Left => &self.left_swing,
        }
    }
}

/// A subject of the database: a [`GaitSource`].
#[derive(Debug, Clone, PartialEq)]
pub struct Subject {
    /// Identifier.
    pub id: String,
    /// What the subject is.
    pub description: String,
    /// The age group it serves, where given.
    pub population: Option<AgeGroup>,
    /// The normative file of its pelvis and leg angles, where given.
    pub normative_source: Option<String>,
    /// Body dimensions, where known.
    pub body: Option<BodyDimensions>,
    /// Keyframes per speed.
    pub speeds: BTreeMap<Speed, SpeedKeyframes>,
}

impl GaitSource for Subject {
    fn speeds(&self) -> Vec<Speed> {
        self.speeds.keys().copied().collect()
    }

    fn keyframe(&self, speed: Speed, swing: Side, phase: f64) -> Result<Keyframe> {
        check_phase(phase)?;
        let s = self.speeds.get(&speed).ok_or(Error::MissingSpeed { speed })?;
        s.track(swing).sample(phase)
    }

    fn timing(&self, speed: Speed) -> Result<GaitTiming> {
        Ok(self.speeds.get(&speed).ok_or(Error::MissingSpeed { speed })?.timing)
    }
}

/// A gait keyframe database: the file's metadata and its subjects, ready to sample.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeDatabase {
    /// The file as read (metadata and raw keyframes).
    pub file: DatabaseFile,
    /// The subjects.
    pub subjects: Vec<Subject>,
}

impl KeyframeDatabase {
    /// The database shipped with the crate (built from Schwartz et al. 2008 and a DeepMimic
    /// walking clip; see `gait/data/README.md`). Parsed once.
    ///
    /// # Errors
    /// [`Error::Data`] if the bundled file is broken (a packaging bug).
    ///
    /// ```
    /// use gait::{GaitSource, KeyframeDatabase, Speed};
    /// let db = KeyframeDatabase::bundled()?;
    /// let subject = &db.subjects[0];
    /// assert_eq!(subject.speeds().len(), 5);
    /// let k = subject.keyframe(Speed::Free, dhm::Side::Right, 1.0)?;
    /// // at the right heel strike the right hip is flexed
    /// assert!(k.joint(dhm::Dof::RightHipFlexion) > 0.2);
    /// # Ok::<(), gait::Error>(())
    /// ```
    pub fn bundled() -> Result<&'static KeyframeDatabase> {
        static DB: OnceLock<std::result::Result<KeyframeDatabase, String>> = OnceLock::new();
        DB.get_or_init(|| {
            KeyframeDatabase::from_json(BUNDLED_JSON, "<bundled>").map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(|m| Error::Data {
            file: "<bundled>".into(),
            field: String::new(),
            message: m.clone(),
        })
    }

    /// The default subject of the bundled database: its first, the adult.
    ///
    /// # Errors
    /// As [`bundled`](Self::bundled).
    pub fn bundled_subject() -> Result<&'static Subject> {
        let db = KeyframeDatabase::bundled()?;
        db.subjects.first().ok_or_else(|| Error::Data {
            file: "<bundled>".into(),
            field: "subjects".into(),
            message: "no subject".into(),
        })
    }

    /// The bundled subject for walkers of `age` ([`subject_for`](Self::subject_for)).
    ///
    /// # Errors
    /// As [`bundled`](Self::bundled); [`Error::UnknownSubject`].
    ///
    /// ```
    /// use gait::{GaitSource, KeyframeDatabase, Speed};
    /// let older = KeyframeDatabase::bundled_for(dhm::AgeGroup::Older)?;
    /// let adult = KeyframeDatabase::bundled_for(dhm::AgeGroup::Adult)?;
    /// // older adults take shorter steps per step rate (Hollman et al. 2011)
    /// let wr = |s: &gait::Subject| s.timing(Speed::Free).unwrap().walk_ratio_m_per_step_per_min;
    /// assert!(wr(older) < wr(adult));
    /// # Ok::<(), gait::Error>(())
    /// ```
    pub fn bundled_for(age: AgeGroup) -> Result<&'static Subject> {
        KeyframeDatabase::bundled()?.subject_for(age)
    }

    /// The subject whose population is `age`.
    ///
    /// # Errors
    /// [`Error::UnknownSubject`] naming the age group when no subject serves it.
    pub fn subject_for(&self, age: AgeGroup) -> Result<&Subject> {
        self.subjects
            .iter()
            .find(|s| s.population == Some(age))
            .ok_or_else(|| Error::UnknownSubject { id: format!("<population {age:?}>") })
    }

    /// Parses and validates a database text; `file` names it in errors.
    ///
    /// # Errors
    /// [`Error::Json`] for malformed JSON, [`Error::Data`] naming the field at fault.
    pub fn from_json(text: &str, file: &str) -> Result<KeyframeDatabase> {
        let f: DatabaseFile = serde_json::from_str(text)
            .map_err(|source| Error::Json { file: file.to_string(), source })?;
        KeyframeDatabase::from_file(f, file)
    }

    /// Reads a database file.
    ///
    /// # Errors
    /// [`Error::Io`], and as [`from_json`](Self::from_json).
    pub fn load(path: impl AsRef<Path>) -> Result<KeyframeDatabase> {
        let p = path.as_ref();
        let text = std::fs::read_to_string(p)
            .map_err(|source| Error::Io { path: p.display().to_string(), source })?;
        KeyframeDatabase::from_json(&text, &p.display().to_string())
    }

    /// Validates a [`DatabaseFile`] and builds the sampling tracks.
    ///
    /// # Errors
    /// [`Error::Data`] naming the field at fault.
    pub fn from_file(f: DatabaseFile, file: &str) -> Result<KeyframeDatabase> {
        let bad =
            |field: String, message: String| Error::Data { file: file.to_string(), field, message };
        if f.format != FORMAT {
            return Err(bad("format".into(), format!("expected `{FORMAT}`, got `{}`", f.format)));
        }
        if f.version != VERSION {
            return Err(bad("version".into(), format!("expected {VERSION}, got {}", f.version)));
        }
        let mut subjects = Vec::with_capacity(f.subjects.len());
        for (si, s) in f.subjects.iter().enumerate() {
            let mut speeds = BTreeMap::new();
            for (ki, sp) in s.speeds.iter().enumerate() {
                let at = format!("subjects[{si}].speeds[{ki}]");
                if speeds.contains_key(&sp.speed) {
                    return Err(bad(format!("{at}.speed"), format!("{:?} twice", sp.speed)));
                }
                let t = sp.timing;
                if !(t.walk_ratio_m_per_step_per_min.is_finite()
                    && t.walk_ratio_m_per_step_per_min > 0.0
                    && t.reference_leg_length_m.is_finite()
                    && t.reference_leg_length_m > 0.0)
                {
                    return Err(bad(format!("{at}.timing"), "must be finite and > 0".into()));
                }
                let right = track_of(&sp.phases, &sp.right_swing, &format!("{at}.right_swing"))
                    .map_err(|(field, m)| bad(field, m))?;
                let left = track_of(&sp.phases, &sp.left_swing, &format!("{at}.left_swing"))
                    .map_err(|(field, m)| bad(field, m))?;
                speeds.insert(
                    sp.speed,
                    SpeedKeyframes { timing: t, right_swing: right, left_swing: left },
                );
            }
            if let Some(b) = &s.body {
                b.validate().map_err(|e| bad(format!("subjects[{si}].body"), e.to_string()))?;
            }
            subjects.push(Subject {
                id: s.id.clone(),
                description: s.description.clone(),
                population: s.population,
                normative_source: s.normative_source.clone(),
                body: s.body.clone(),
                speeds,
            });
        }
        Ok(KeyframeDatabase { file: f, subjects })
    }

    /// The subject with this id.
    ///
    /// # Errors
    /// [`Error::UnknownSubject`].
    pub fn subject(&self, id: &str) -> Result<&Subject> {
        self.subjects
            .iter()
            .find(|s| s.id == id)
            .ok_or_else(|| Error::UnknownSubject { id: id.to_string() })
    }

    /// The database as JSON text (pretty-printed, one number per line is avoided: arrays of
    /// numbers stay on one line).
    ///
    /// # Errors
    /// [`Error::Json`] (not expected for finite data).
    pub fn to_json(&self) -> Result<String> {
        file_to_json(&self.file)
    }
}

/// Serializes a [`DatabaseFile`] as indented JSON with number arrays kept on one line.
///
/// # Errors
/// [`Error::Json`].
pub fn file_to_json(f: &DatabaseFile) -> Result<String> {
    let text = serde_json::to_string_pretty(f)
        .map_err(|source| Error::Json { file: "<output>".into(), source })?;
    // Join the lines of arrays that hold only numbers.
    let mut out = String::with_capacity(text.len());
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.trim_end().ends_with('[') {
            let mut items = Vec::new();
            let mut closing = None;
            let mut buffered = Vec::new();
            while let Some(next) = lines.peek() {
                let t = next.trim();
                if t.starts_with(']') {
                    closing = Some(next.to_string());
                    lines.next();
                    break;
                }
                let item = t.trim_end_matches(',');
                if item.parse::<f64>().is_err() {
                    break;
                }
                items.push(item.to_string());
                buffered.push(next.to_string());
                lines.next();
            }
            match closing {
                Some(c) if !items.is_empty() => {
                    out.push_str(line.trim_end());
                    out.push_str(&items.join(", "));
                    out.push_str(c.trim_start());
                    out.push('\n');
                }
                _ => {
                    out.push_str(line);
                    out.push('\n');
                    for b in buffered {
                        out.push_str(&b);
                        out.push('\n');
                    }
                    if let Some(c) = closing {
                        out.push_str(&c);
                        out.push('\n');
                    }
                }
            }
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    Ok(out)
}

/// Builds one side's track from the file's channel map (degrees → radians).
fn track_of(
    phases: &[f64],
    channels: &BTreeMap<String, ChannelFile>,
    at: &str,
) -> std::result::Result<KeyframeTrack, (String, String)> {
    let n = phases.len();
    let mut keys: Vec<Keyframe> = phases.iter().map(|&p| Keyframe::zero(p)).collect();
    for (name, c) in channels {
        let ch = Channel::from_name(name)
            .ok_or_else(|| (format!("{at}.{name}"), "unknown channel name".to_string()))?;
        for (what, v) in
            [("angle", &c.angle), ("velocity", &c.velocity), ("acceleration", &c.acceleration)]
        {
            if v.len() != n {
                return Err((
                    format!("{at}.{name}.{what}"),
                    format!("{} values for {n} phases", v.len()),
                ));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err((format!("{at}.{name}.{what}[{i}]"), "not finite".into()));
            }
        }
        let i = ch.index();
        for (k, key) in keys.iter_mut().enumerate() {
            key.angle[i] = c.angle[k].to_radians();
            key.velocity[i] = c.velocity[k].to_radians();
            key.acceleration[i] = c.acceleration[k].to_radians();
        }
    }
    KeyframeTrack::new(keys).map_err(|e| (format!("{at}.phases"), e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_database_is_valid_and_consistent() {
        let s = KeyframeDatabase::bundled_subject().unwrap();
        for speed in Speed::ALL {
            // F_r(1) and F_l(0) are the same instant, and F_l(1), F_r(0).
            let a = s.keyframe(speed, Side::Right, 1.0).unwrap();
            let b = s.keyframe(speed, Side::Left, 0.0).unwrap();
            let c = s.keyframe(speed, Side::Left, 1.0).unwrap();
            let d = s.keyframe(speed, Side::Right, 0.0).unwrap();
            for i in 0..crate::CHANNEL_COUNT {
                assert!((a.angle[i] - b.angle[i]).abs() < 1e-6, "{speed:?} channel {i}");
                assert!((c.angle[i] - d.angle[i]).abs() < 1e-6, "{speed:?} channel {i}");
                assert!((a.velocity[i] - b.velocity[i]).abs() < 1e-4, "{speed:?} channel {i}");
            }
        }
    }

    #[test]
    fn bad_files_name_the_field() {
        let mut f = KeyframeDatabase::bundled().unwrap().file.clone();
        let hip = f.subjects[0].speeds[0].right_swing["hip_r_flexion"].clone();
        f.subjects[0].speeds[0].right_swing.insert("tail_wag".into(), hip);
        let e = KeyframeDatabase::from_file(f, "x.json").unwrap_err().to_string();
        assert!(e.contains("tail_wag"), "{e}");
        let mut f = KeyframeDatabase::bundled().unwrap().file.clone();
        if let Some(c) = f.subjects[0].speeds[1].left_swing.get_mut("knee_l_flexion") {
            c.angle[3] = f64::NAN;
        }
        let e = KeyframeDatabase::from_file(f, "x.json").unwrap_err().to_string();
        assert!(e.contains("knee_l_flexion.angle[3]"), "{e}");
        assert!(matches!(KeyframeDatabase::from_json("{", "y.json"), Err(Error::Json { .. })));
    }

    #[test]
    fn each_age_group_has_its_subject() {
        let db = KeyframeDatabase::bundled().unwrap();
        for age in [AgeGroup::Adult, AgeGroup::Older, AgeGroup::Child] {
            let s = db.subject_for(age).unwrap();
            assert_eq!(s.population, Some(age));
            assert!(s.normative_source.as_deref().is_some_and(|p| p.ends_with(".json")));
        }
        // the adult is the default subject
        assert_eq!(KeyframeDatabase::bundled_subject().unwrap().population, Some(AgeGroup::Adult));
        // a file without populations serves none, and says so
        let mut f = db.file.clone();
        for s in &mut f.subjects {
            s.population = None;
        }
        let bare = KeyframeDatabase::from_file(f, "x.json").unwrap();
        let e = bare.subject_for(AgeGroup::Older).unwrap_err();
        assert!(
            matches!(e, Error::UnknownSubject { .. }) && e.to_string().contains("Older"),
            "{e}"
        );
    }

    #[test]
    fn json_round_trip() {
        let db = KeyframeDatabase::bundled().unwrap();
        let text = db.to_json().unwrap();
        let back = KeyframeDatabase::from_json(&text, "<rt>").unwrap();
        assert_eq!(back.file, db.file);
    }
}
