//! Stage timings in the order they ran.

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Seconds per stage, in the order the stages ran; a JSON object whose keys keep that
/// order (`{"route": 0.0004, "walk": 0.012, …}`).
///
/// ```
/// let mut s = accessibility::Seconds::default();
/// s.push("read", 0.5);
/// s.push("model", 1.0);
/// assert_eq!(serde_json::to_string(&s).unwrap(), r#"{"read":0.5,"model":1.0}"#);
/// assert_eq!(s.total(), 1.5);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Seconds(pub Vec<(String, f64)>);

impl Seconds {
    /// Appends a stage (or adds to it when it is already there).
    pub fn push(&mut self, stage: impl Into<String>, seconds: f64) {
        let stage = stage.into();
        match self.0.iter_mut().find(|(k, _)| *k == stage) {
            Some(e) => e.1 += seconds,
            None => self.0.push((stage, seconds)),
        }
    }

    /// Puts stages first (the CLI's read and model stages), keeping their order.
    pub fn prepend(&mut self, stages: impl IntoIterator<Item = (String, f64)>) {
        let mut v: Vec<(String, f64)> = stages.into_iter().collect();
        v.append(&mut self.0);
        self.0 = v;
    }

    /// A stage's seconds.
    pub fn get(&self, stage: &str) -> Option<f64> {
        self.0.iter().find(|(k, _)| k == stage).map(|e| e.1)
    }

    /// All stages' seconds.
    pub fn total(&self) -> f64 {
        self.0.iter().map(|e| e.1).sum()
    }
}

impl Serialize for Seconds {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Seconds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Seconds;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of stage names to seconds")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Seconds, A::Error> {
                let mut out = Seconds::default();
                while let Some((k, v)) = a.next_entry::<String, f64>()? {
                    out.0.push((k, v));
                }
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}
