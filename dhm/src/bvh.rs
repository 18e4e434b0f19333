//! BVH (Biovision Hierarchy) export of a motion, and a small reader for round trips.
//!
//! # What is written
//!
//! * **Axes.** BVH is conventionally Y-up. The file is written Y-up with the walking
//!   direction along BVH +X: a point `(x, y, z)` of this crate (Z up, Y left) is written
//!   `(x, z, −y)`. Blender's importer with its default axis setting (Forward −Z, Up Y) turns
//!   this back into exactly this crate's frame (Blender is Z up too): the body stands upright
//!   and walks along Blender's +X.
//! * **Units.** [`BvhUnits::Metres`] by default: Blender's scene unit is the metre, so the
//!   import at Scale 1.0 gives a life-size figure. [`BvhUnits::Centimetres`] writes every
//!   OFFSET and root position ×100, the convention of many motion-capture tools (import into
//!   Blender with Scale 0.01). Offsets and positions always share one unit.
//! * **Channels.** The root has 6 (`Xposition Yposition Zposition Yrotation Zrotation
//!   Xrotation`: heading, pitch, roll); every other joint has **three** rotation channels even
//!   if it has fewer DOF, because Blender's importer reads all three rotation channels of a
//!   joint as soon as one is present. The joint's own DOFs come first, in its order of
//!   rotations (BVH applies the channels as `R = R₁·R₂·R₃`), then the unused axes, always 0.
//!   Angles are degrees, with [`BvhOptions::decimals`] decimals (default 6, i.e. rounding
//!   below 1e-8 rad).
//! * **End sites** for the head (vertex), hands (metacarpal heads) and toes (toe tip).

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use glam::{DQuat, DVec3, EulerRot};

use crate::error::{Error, Result};
use crate::joint::{Axis, Dof, Joint, Side, JOINT_COUNT};
use crate::pose::Pose;
use crate::skeleton::Skeleton;

/// A sequence of poses at a constant frame rate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Motion {
    /// Time between frames, s (> 0).
    pub frame_time_s: f64,
    /// The poses, one per frame.
    pub poses: Vec<Pose>,
}

impl Motion {
    /// An empty motion at `frame_rate` frames per second.
    ///
    /// ```
    /// let m = dhm::Motion::with_frame_rate(100.0);
    /// assert!((m.frame_time_s - 0.01).abs() < 1e-15);
    /// ```
    pub fn with_frame_rate(frame_rate: f64) -> Motion {
        Motion { frame_time_s: 1.0 / frame_rate, poses: Vec::new() }
    }

    /// Duration, s (frames × frame time).
    pub fn duration(&self) -> f64 {
        self.poses.len() as f64 * self.frame_time_s
    }
}

/// Length unit of a BVH file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BvhUnits {
    /// Metres (Blender: import at Scale 1.0).
    Metres,
    /// Centimetres (import into Blender at Scale 0.01).
    Centimetres,
}

impl BvhUnits {
    /// File units per metre.
    pub fn per_metre(self) -> f64 {
        match self {
            BvhUnits::Metres => 1.0,
            BvhUnits::Centimetres => 100.0,
        }
    }
}

/// Options of the BVH writer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BvhOptions {
    /// Unit of OFFSETs and root positions.
    pub units: BvhUnits,
    /// Decimals of every number (angles in degrees, lengths in `units`); 1..=12.
    pub decimals: usize,
}

impl Default for BvhOptions {
    /// Metres, 6 decimals.
    fn default() -> BvhOptions {
        BvhOptions { units: BvhUnits::Metres, decimals: 6 }
    }
}

/// One BVH channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BvhChannel {
    /// `Xposition`.
    XPosition,
    /// `Yposition`.
    YPosition,
    /// `Zposition`.
    ZPosition,
    /// `Xrotation`.
    XRotation,
    /// `Yrotation`.
    YRotation,
    /// `Zrotation`.
    ZRotation,
}

impl BvhChannel {
    /// The keyword in the file.
    pub fn keyword(self) -> &'static str {
        match self {
            BvhChannel::XPosition => "Xposition",
            BvhChannel::YPosition => "Yposition",
            BvhChannel::ZPosition => "Zposition",
            BvhChannel::XRotation => "Xrotation",
            BvhChannel::YRotation => "Yrotation",
            BvhChannel::ZRotation => "Zrotation",
        }
    }

    fn parse(s: &str) -> Option<BvhChannel> {
        Some(match s.to_ascii_lowercase().as_str() {
            "xposition" => BvhChannel::XPosition,
            "yposition" => BvhChannel::YPosition,
            "zposition" => BvhChannel::ZPosition,
            "xrotation" => BvhChannel::XRotation,
            "yrotation" => BvhChannel::YRotation,
            "zrotation" => BvhChannel::ZRotation,
            _ => return None,
        })
    }
}

/// This crate's frame to BVH's: `(x, y, z) → (x, z, −y)`.
fn to_bvh(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.z, -v.y)
}

/// BVH channel and sign for a rotation about one of this crate's axes.
fn bvh_axis(axis: Axis) -> (BvhChannel, f64) {
    match axis {
        Axis::X => (BvhChannel::XRotation, 1.0),
        Axis::Y => (BvhChannel::ZRotation, -1.0),
        Axis::Z => (BvhChannel::YRotation, 1.0),
    }
}

/// The three rotation channels of a non-root joint: its DOFs first (with the factor that
/// turns the anatomical angle into the BVH rotation), then the unused axes (`None`).
fn joint_channels(joint: Joint) -> [(BvhChannel, Option<(Dof, f64)>); 3] {
    let mut out = [(BvhChannel::XRotation, None); 3];
    let mut used = Vec::with_capacity(3);
    for (k, d) in joint.dofs().iter().enumerate() {
        let (ch, s) = bvh_axis(d.axis());
        out[k] = (ch, Some((*d, s * d.sign())));
        used.push(ch);
    }
    let mut k = joint.dofs().len();
    for ch in [BvhChannel::XRotation, BvhChannel::YRotation, BvhChannel::ZRotation] {
        if k < 3 && !used.contains(&ch) {
            out[k] = (ch, None);
            k += 1;
        }
    }
    out
}

const ROOT_CHANNELS: [BvhChannel; 6] = [
    BvhChannel::XPosition,
    BvhChannel::YPosition,
    BvhChannel::ZPosition,
    BvhChannel::YRotation,
    BvhChannel::ZRotation,
    BvhChannel::XRotation,
];

fn children(joint: Joint) -> impl Iterator<Item = Joint> {
    Joint::ALL.into_iter().filter(move |c| c.parent() == Some(joint))
}

fn end_site(skeleton: &Skeleton, joint: Joint) -> Option<DVec3> {
    match joint {
        Joint::Head => Some(skeleton.head_top_offset()),
        Joint::RightWrist => Some(skeleton.hand_tip_offset(Side::Right)),
        Joint::LeftWrist => Some(skeleton.hand_tip_offset(Side::Left)),
        Joint::RightToe => Some(skeleton.toe_tip_offset(Side::Right)),
        Joint::LeftToe => Some(skeleton.toe_tip_offset(Side::Left)),
        _ => None,
    }
}

/// Writes `motion` as BVH text (see the module docs for axes, units and channels).
///
/// # Errors
/// [`Error::InvalidMotion`] for a non-positive or non-finite frame time, no frames, a
/// non-finite pose, or `decimals` outside 1..=12; [`Error::Io`] from the writer.
///
/// ```
/// use dhm::{bvh, Body, Motion, Sex};
/// let body = Body::new(1.7, Sex::Female, None)?;
/// let mut motion = Motion::with_frame_rate(30.0);
/// motion.poses.push(body.skeleton().rest_pose());
/// let mut text = Vec::new();
/// bvh::write_bvh(body.skeleton(), &motion, &bvh::BvhOptions::default(), &mut text)?;
/// let text = String::from_utf8(text).unwrap();
/// assert!(text.starts_with("HIERARCHY\nROOT pelvis"));
/// assert!(text.contains("Frames: 1"));
/// # Ok::<(), dhm::Error>(())
/// ```
pub fn write_bvh<W: Write>(
    skeleton: &Skeleton,
    motion: &Motion,
    options: &BvhOptions,
    mut out: W,
) -> Result<()> {
    let text = to_bvh_string(skeleton, motion, options)?;
    out.write_all(text.as_bytes())?;
    Ok(())
}

/// [`write_bvh`] to a file (created or truncated).
///
/// # Errors
/// As [`write_bvh`], plus [`Error::Io`] for the file.
pub fn write_bvh_file(
    skeleton: &Skeleton,
    motion: &Motion,
    options: &BvhOptions,
    path: impl AsRef<Path>,
) -> Result<()> {
    let text = to_bvh_string(skeleton, motion, options)?;
    std::fs::write(path, text)?;
    Ok(())
}

/// [`write_bvh`] into a `String`.
///
/// # Errors
/// As [`write_bvh`].
pub fn to_bvh_string(skeleton: &Skeleton, motion: &Motion, options: &BvhOptions) -> Result<String> {
    if !(motion.frame_time_s.is_finite() && motion.frame_time_s > 0.0) {
        return Err(Error::InvalidMotion {
            field: "frame_time_s",
            message: format!("must be finite and > 0, is {}", motion.frame_time_s),
        });
    }
    if motion.poses.is_empty() {
        return Err(Error::InvalidMotion { field: "poses", message: "no frames".into() });
    }
    if !(1..=12).contains(&options.decimals) {
        return Err(Error::InvalidMotion {
            field: "decimals",
            message: format!("must be 1..=12, is {}", options.decimals),
        });
    }
    for (i, p) in motion.poses.iter().enumerate() {
        p.validate().map_err(|e| Error::InvalidMotion {
            field: "poses",
            message: format!("frame {i}: {e}"),
        })?;
    }
    let scale = options.units.per_metre();
    let prec = options.decimals;
    let mut s = String::with_capacity(4096 + motion.poses.len() * 60 * (prec + 6));
    s.push_str("HIERARCHY\n");
    write_joint(&mut s, skeleton, Joint::Pelvis, 0, scale, prec);
    let _ = writeln!(
        s,
        "MOTION\nFrames: {}\nFrame Time: {:.9}",
        motion.poses.len(),
        motion.frame_time_s
    );
    for p in &motion.poses {
        let pos = to_bvh(p.root_position) * scale;
        let (yaw, pitch, roll) = p.root_euler_zyx();
        let root = [pos.x, pos.y, pos.z, yaw.to_degrees(), -pitch.to_degrees(), roll.to_degrees()];
        let mut first = true;
        let mut push = |s: &mut String, v: f64| {
            if !first {
                s.push(' ');
            }
            first = false;
            // Avoid "-0.000000".
            let v = if v == 0.0 { 0.0 } else { v };
            let _ = write!(s, "{v:.prec$}");
        };
        for v in root {
            push(&mut s, v);
        }
        for j in hierarchy_order() {
            if j == Joint::Pelvis {
                continue;
            }
            for (_, dof) in joint_channels(j) {
                let v = match dof {
                    Some((d, f)) => f * p.angles[d.index()].to_degrees(),
                    None => 0.0,
                };
                push(&mut s, v);
            }
        }
        s.push('\n');
    }
    Ok(s)
}

/// Joints in the order the hierarchy lists them (depth first, children by index); this is
/// the order of the channels in each MOTION line.
fn hierarchy_order() -> [Joint; JOINT_COUNT] {
    fn visit(j: Joint, out: &mut [Joint; JOINT_COUNT], n: &mut usize) {
        out[*n] = j;
        *n += 1;
        for c in children(j) {
            visit(c, out, n);
        }
    }
    let mut out = [Joint::Pelvis; JOINT_COUNT];
    let mut n = 0;
    visit(Joint::Pelvis, &mut out, &mut n);
    out
}

fn write_joint(s: &mut String, sk: &Skeleton, j: Joint, depth: usize, scale: f64, prec: usize) {
    let ind = "  ".repeat(depth);
    let o = to_bvh(sk.offset(j)) * scale;
    let kw = if j == Joint::Pelvis { "ROOT" } else { "JOINT" };
    let _ = writeln!(s, "{ind}{kw} {}\n{ind}{{", j.name());
    let _ =
        writeln!(s, "{ind}  OFFSET {:.prec$} {:.prec$} {:.prec$}", o.x + 0.0, o.y + 0.0, o.z + 0.0);
    if j == Joint::Pelvis {
        let names: Vec<&str> = ROOT_CHANNELS.iter().map(|c| c.keyword()).collect();
        let _ = writeln!(s, "{ind}  CHANNELS 6 {}", names.join(" "));
    } else {
        let names: Vec<&str> = joint_channels(j).iter().map(|(c, _)| c.keyword()).collect();
        let _ = writeln!(s, "{ind}  CHANNELS 3 {}", names.join(" "));
    }
    for c in children(j) {
        write_joint(s, sk, c, depth + 1, scale, prec);
    }
    if let Some(e) = end_site(sk, j) {
        let e = to_bvh(e) * scale;
        let _ = writeln!(
            s,
            "{ind}  End Site\n{ind}  {{\n{ind}    OFFSET {:.prec$} {:.prec$} {:.prec$}\n{ind}  }}",
            e.x + 0.0,
            e.y + 0.0,
            e.z + 0.0
        );
    }
    let _ = writeln!(s, "{ind}}}");
}

/// One joint of a parsed BVH file, in file units and axes.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhJoint {
    /// Joint name.
    pub name: String,
    /// Index of the parent in [`BvhDocument::joints`].
    pub parent: Option<usize>,
    /// OFFSET from the parent.
    pub offset: DVec3,
    /// Channels in file order.
    pub channels: Vec<BvhChannel>,
    /// End Site offset, if the joint has one.
    pub end_site: Option<DVec3>,
}

/// A parsed BVH file: hierarchy and raw channel values (file units, degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct BvhDocument {
    /// Joints in file order (parents before children).
    pub joints: Vec<BvhJoint>,
    /// Frame time, s.
    pub frame_time_s: f64,
    /// One row of channel values per frame, in the joints' channel order.
    pub frames: Vec<Vec<f64>>,
}

impl BvhDocument {
    /// Total number of channels (values per frame).
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }
}

/// Parses BVH text (any hierarchy).
///
/// # Errors
/// [`Error::BvhParse`] with the line number for anything malformed: unknown keywords,
/// unbalanced braces, bad numbers, fewer or more motion values than the announced frames ×
/// channels.
///
/// ```
/// let text = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n \
///             End Site\n {\n OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n";
/// let doc = dhm::bvh::read_bvh(text)?;
/// assert_eq!(doc.frames, vec![vec![1.0, 2.0, 3.0]]);
/// assert!(dhm::bvh::read_bvh("HIERARCHY\nROOT a\n{\n").is_err());
/// # Ok::<(), dhm::Error>(())
/// ```
pub fn read_bvh(text: &str) -> Result<BvhDocument> {
    let mut tokens = Tokens::new(text);
    tokens.expect("HIERARCHY")?;
    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut stack: Vec<Option<usize>> = Vec::new(); // None = an End Site block
    let (kw, line) = tokens.next_token()?;
    if !kw.eq_ignore_ascii_case("ROOT") {
        return Err(Error::BvhParse { line, message: format!("expected ROOT, found `{kw}`") });
    }
    parse_joint_header(&mut tokens, &mut joints, None)?;
    stack.push(Some(0));
    while let Some(top) = stack.last().copied() {
        let (kw, line) = tokens.next_token()?;
        match kw.to_ascii_uppercase().as_str() {
            "OFFSET" => {
                let v = DVec3::new(tokens.number()?, tokens.number()?, tokens.number()?);
                match top {
                    Some(j) => joints[j].offset = v,
                    None => {
                        let parent = stack.iter().rev().flatten().next().copied();
                        if let Some(p) = parent {
                            joints[p].end_site = Some(v);
                        }
                    }
                }
            }
            "CHANNELS" => {
                let j =
                    top.ok_or(Error::BvhParse { line, message: "CHANNELS in End Site".into() })?;
                let n = tokens.number()?;
                if !((0.0..=6.0).contains(&n) && n.fract() == 0.0) {
                    return Err(Error::BvhParse {
                        line,
                        message: format!("bad channel count {n}"),
                    });
                }
                for _ in 0..n as usize {
                    let (c, l) = tokens.next_token()?;
                    let ch = BvhChannel::parse(c).ok_or_else(|| Error::BvhParse {
                        line: l,
                        message: format!("unknown channel `{c}`"),
                    })?;
                    joints[j].channels.push(ch);
                }
            }
            "JOINT" => {
                let parent =
                    top.ok_or(Error::BvhParse { line, message: "JOINT in End Site".into() })?;
                parse_joint_header(&mut tokens, &mut joints, Some(parent))?;
                stack.push(Some(joints.len() - 1));
            }
            "END" => {
                tokens.expect("Site")?;
                tokens.expect("{")?;
                stack.push(None);
            }
            "}" => {
                stack.pop();
            }
            _ => {
                return Err(Error::BvhParse { line, message: format!("unexpected `{kw}`") });
            }
        }
    }
    tokens.expect("MOTION")?;
    tokens.expect("Frames:")?;
    let (n, line) = tokens.next_token()?;
    let frame_count: usize = n
        .parse()
        .map_err(|_| Error::BvhParse { line, message: format!("bad frame count `{n}`") })?;
    tokens.expect("Frame")?;
    tokens.expect("Time:")?;
    let frame_time = tokens.number()?;
    let per_frame: usize = joints.iter().map(|j| j.channels.len()).sum();
    let mut frames = Vec::with_capacity(frame_count.min(1 << 20));
    for _ in 0..frame_count {
        let mut row = Vec::with_capacity(per_frame);
        for _ in 0..per_frame {
            row.push(tokens.number()?);
        }
        frames.push(row);
    }
    if let Some((t, line)) = tokens.try_next() {
        return Err(Error::BvhParse {
            line,
            message: format!("unexpected `{t}` after the last frame"),
        });
    }
    Ok(BvhDocument { joints, frame_time_s: frame_time, frames })
}

fn parse_joint_header(
    tokens: &mut Tokens<'_>,
    joints: &mut Vec<BvhJoint>,
    parent: Option<usize>,
) -> Result<()> {
    let (name, _) = tokens.next_token()?;
    joints.push(BvhJoint {
        name: name.to_string(),
        parent,
        offset: DVec3::ZERO,
        channels: Vec::new(),
        end_site: None,
    });
    tokens.expect("{")
}

struct Tokens<'a> {
    iter: Box<dyn Iterator<Item = (&'a str, usize)> + 'a>,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Tokens<'a> {
        let iter = text
            .lines()
            .enumerate()
            .flat_map(|(i, l)| l.split_whitespace().map(move |t| (t, i + 1)));
        Tokens { iter: Box::new(iter), last_line: 1 }
    }

    fn try_next(&mut self) -> Option<(&'a str, usize)> {
        let t = self.iter.next();
        if let Some((_, l)) = t {
            self.last_line = l;
        }
        t
    }

    fn next_token(&mut self) -> Result<(&'a str, usize)> {
        self.try_next().ok_or(Error::BvhParse {
            line: self.last_line,
            message: "unexpected end of file".into(),
        })
    }

    fn expect(&mut self, word: &str) -> Result<()> {
        let (t, line) = self.next_token()?;
        if t.eq_ignore_ascii_case(word) {
            Ok(())
        } else {
            Err(Error::BvhParse { line, message: format!("expected `{word}`, found `{t}`") })
        }
    }

    fn number(&mut self) -> Result<f64> {
        let (t, line) = self.next_token()?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(Error::BvhParse { line, message: format!("bad number `{t}`") }),
        }
    }
}

/// Reads back a motion written by [`write_bvh`] (with the given `units`): the hierarchy
/// must be this crate's (joint names and channel layout), the bone lengths may differ.
///
/// # Errors
/// [`Error::BvhParse`] for malformed text; [`Error::BvhMismatch`] naming the joint or
/// channel for another hierarchy or a non-zero value in an unused rotation channel.
///
/// ```
/// use dhm::{bvh, Body, Dof, Motion, Sex};
/// let body = Body::new(1.85, Sex::Male, None)?;
/// let mut motion = Motion::with_frame_rate(100.0);
/// motion.poses.push(body.skeleton().rest_pose().with_degrees(Dof::LeftKneeFlexion, 12.5));
/// let text = bvh::to_bvh_string(body.skeleton(), &motion, &Default::default())?;
/// let back = bvh::motion_from_bvh(&text, bvh::BvhUnits::Metres)?;
/// let knee = back.poses[0].angle(Dof::LeftKneeFlexion);
/// assert!((knee - 12.5f64.to_radians()).abs() < 1e-8);
/// # Ok::<(), dhm::Error>(())
/// ```
pub fn motion_from_bvh(text: &str, units: BvhUnits) -> Result<Motion> {
    motion_from_document(&read_bvh(text)?, units)
}

/// As [`motion_from_bvh`] for an already parsed (or otherwise built) document.
///
/// # Errors
/// [`Error::BvhMismatch`] naming the joint or channel for another hierarchy, a frame with
/// the wrong number of values, or a non-zero value in an unused rotation channel.
pub fn motion_from_document(doc: &BvhDocument, units: BvhUnits) -> Result<Motion> {
    let order = hierarchy_order();
    if doc.joints.len() != JOINT_COUNT {
        return Err(Error::BvhMismatch {
            message: format!("{} joints, expected {JOINT_COUNT}", doc.joints.len()),
        });
    }
    for (bj, j) in doc.joints.iter().zip(order) {
        if bj.name != j.name() {
            return Err(Error::BvhMismatch {
                message: format!("joint `{}` where `{}` was expected", bj.name, j.name()),
            });
        }
        let expected: Vec<BvhChannel> = if j == Joint::Pelvis {
            ROOT_CHANNELS.to_vec()
        } else {
            joint_channels(j).iter().map(|(c, _)| *c).collect()
        };
        if bj.channels != expected {
            return Err(Error::BvhMismatch {
                message: format!("channels of `{}` differ", bj.name),
            });
        }
    }
    let scale = units.per_metre();
    let mut motion =
        Motion { frame_time_s: doc.frame_time_s, poses: Vec::with_capacity(doc.frames.len()) };
    let per_frame = doc.channel_count();
    for (fi, row) in doc.frames.iter().enumerate() {
        if row.len() != per_frame {
            return Err(Error::BvhMismatch {
                message: format!("frame {fi} has {} values, expected {per_frame}", row.len()),
            });
        }
        let pos = DVec3::new(row[0], row[1], row[2]) / scale;
        let root_position = DVec3::new(pos.x, -pos.z, pos.y);
        let (yaw, pitch, roll) = (row[3].to_radians(), -row[4].to_radians(), row[5].to_radians());
        let mut pose = Pose::new(root_position, DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll));
        let mut k = 6;
        for j in &order[1..] {
            for (ch, dof) in joint_channels(*j) {
                let v = row[k];
                k += 1;
                match dof {
                    Some((d, f)) => pose.angles[d.index()] = (v / f).to_radians(),
                    None if v.abs() > 1e-9 => {
                        return Err(Error::BvhMismatch {
                            message: format!(
                                "frame {fi}: joint `{}` rotates about its unused {}",
                                j.name(),
                                ch.keyword()
                            ),
                        })
                    }
                    None => {}
                }
            }
        }
        motion.poses.push(pose);
    }
    Ok(motion)
}
