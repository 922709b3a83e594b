//! BVH: a joint hierarchy with offsets and channels, then frames of channel values. Any
//! rotation order, position channels on any joint, any unit (the caller scales).

use super::DataError;
use glam::{Quat, Vec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub parent: Option<usize>,
    pub offset: Vec3,
    pub channels: Vec<Channel>,
    /// Index of this joint's first value in a frame.
    pub first_value: usize,
    /// `End Site` offset, if the joint has one.
    pub end: Option<Vec3>,
}

#[derive(Clone, Debug)]
pub struct Bvh {
    pub joints: Vec<Joint>,
    pub frame_time: f32,
    /// Channel values per frame, in file units and degrees.
    pub frames: Vec<Vec<f32>>,
}

impl Bvh {
    pub fn parse(name: &str, text: &str) -> Result<Bvh, DataError> {
        Parser { name, tokens: tokenize(text), pos: 0 }.file()
    }

    pub fn load(path: &std::path::Path) -> Result<Bvh, DataError> {
        let text = super::read::text(path)?;
        Bvh::parse(&path.display().to_string(), &text)
    }

    pub fn fps(&self) -> f32 {
        1.0 / self.frame_time
    }

    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Local translation and rotation of a joint in a frame (file units). Rotation channels
    /// compose in the order listed (`Zrotation Xrotation Yrotation` → Rz·Rx·Ry).
    pub fn local(&self, frame: usize, joint: usize) -> (Vec3, Quat) {
        let j = &self.joints[joint];
        let values = &self.frames[frame][j.first_value..j.first_value + j.channels.len()];
        let mut t = j.offset;
        let mut has_position = [false; 3];
        let mut r = Quat::IDENTITY;
        for (c, v) in j.channels.iter().zip(values) {
            match c {
                Channel::Xposition | Channel::Yposition | Channel::Zposition => {
                    let k = *c as usize;
                    if !has_position[k] {
                        has_position[k] = true;
                        t[k] = 0.0;
                    }
                    t[k] += v;
                }
                Channel::Xrotation => r *= Quat::from_rotation_x(v.to_radians()),
                Channel::Yrotation => r *= Quat::from_rotation_y(v.to_radians()),
                Channel::Zrotation => r *= Quat::from_rotation_z(v.to_radians()),
            }
        }
        (t, r)
    }

    /// World positions and rotations of every joint in a frame (file units).
    pub fn world(&self, frame: usize) -> (Vec<Vec3>, Vec<Quat>) {
        let n = self.joints.len();
        let mut pos = vec![Vec3::ZERO; n];
        let mut rot = vec![Quat::IDENTITY; n];
        for j in 0..n {
            let (t, r) = self.local(frame, j);
            match self.joints[j].parent {
                Some(p) => {
                    pos[j] = pos[p] + rot[p] * t;
                    rot[j] = rot[p] * r;
                }
                None => {
                    pos[j] = t;
                    rot[j] = r;
                }
            }
        }
        (pos, rot)
    }
}

#[derive(Debug)]
struct Token<'a> {
    text: &'a str,
    line: usize,
}

fn tokenize(text: &str) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        for t in line.split_whitespace() {
            // `{`/`}` may touch a name in hand-written files.
            let mut rest = t;
            while !rest.is_empty() {
                let cut =
                    rest.find(['{', '}']).map(|k| if k == 0 { 1 } else { k }).unwrap_or(rest.len());
                out.push(Token { text: &rest[..cut], line: i + 1 });
                rest = &rest[cut..];
            }
        }
    }
    out
}

struct Parser<'a> {
    name: &'a str,
    tokens: Vec<Token<'a>>,
    pos: usize,
}

impl<'a> Parser<'a> {
    fn err(&self, message: impl Into<String>) -> DataError {
        let line = self.tokens.get(self.pos).or(self.tokens.last()).map_or(0, |t| t.line);
        DataError::new(self.name, format!("line {line}: {}", message.into()))
    }

    fn next(&mut self) -> Result<&'a str, DataError> {
        let t = self
            .tokens
            .get(self.pos)
            .map(|t| t.text)
            .ok_or_else(|| self.err("the file ends too early (truncated?)"))?;
        self.pos += 1;
        Ok(t)
    }

    fn expect(&mut self, word: &str) -> Result<(), DataError> {
        let t = self.next()?;
        if t.eq_ignore_ascii_case(word) {
            Ok(())
        } else {
            self.pos -= 1;
            Err(self.err(format!("expected `{word}`, found `{t}`")))
        }
    }

    fn number(&mut self) -> Result<f32, DataError> {
        let t = self.next()?;
        let v: f32 = t.parse().map_err(|_| {
            self.pos -= 1;
            self.err(format!("expected a number, found `{t}`"))
        })?;
        if !v.is_finite() {
            self.pos -= 1;
            return Err(self.err(format!("`{t}` is not a finite number")));
        }
        Ok(v)
    }

    fn vec3(&mut self) -> Result<Vec3, DataError> {
        Ok(Vec3::new(self.number()?, self.number()?, self.number()?))
    }

    fn file(mut self) -> Result<Bvh, DataError> {
        self.expect("HIERARCHY")?;
        let mut joints = Vec::new();
        self.expect("ROOT")?;
        let mut values = 0;
        self.joint(None, &mut joints, &mut values)?;
        if joints.is_empty() {
            return Err(self.err("no joints"));
        }
        self.expect("MOTION")?;
        self.expect("Frames:")?;
        let n = self.number()?;
        if n < 1.0 || n.fract() != 0.0 {
            return Err(self.err(format!("the clip has {n} frames; a clip needs at least one")));
        }
        self.expect("Frame")?;
        self.expect("Time:")?;
        let frame_time = self.number()?;
        if frame_time <= 0.0 {
            return Err(self.err("the frame time must be positive"));
        }
        // Frames are one per line; check each line's count so a wrong channel count is named.
        let first_line = self.tokens.get(self.pos).map(|t| t.line);
        let mut frames = Vec::with_capacity(n as usize);
        for f in 0..n as usize {
            let line = self.tokens.get(self.pos).map(|t| t.line);
            let mut frame = Vec::with_capacity(values);
            while frame.len() < values {
                if self.pos >= self.tokens.len() {
                    return Err(self.err(if frame.is_empty() {
                        format!("the file ends after frame {f} of the {n} the header announces (truncated?)")
                    } else {
                        format!("frame {} has {} values, but the hierarchy declares {values} channels (truncated?)", f + 1, frame.len())
                    }));
                }
                if self.tokens[self.pos].line != line.unwrap_or(0) && first_line.is_some() {
                    return Err(self.err(format!(
                        "frame {} has {} values, but the hierarchy declares {values} channels",
                        f + 1,
                        frame.len()
                    )));
                }
                frame.push(self.number()?);
            }
            if self.tokens.get(self.pos).is_some_and(|t| Some(t.line) == line) {
                return Err(self.err(format!(
                    "frame {} has more values than the {values} channels the hierarchy declares",
                    f + 1
                )));
            }
            frames.push(frame);
        }
        if self.pos < self.tokens.len() {
            return Err(self.err(format!("more data after the {n} frames the header announces")));
        }
        Ok(Bvh { joints, frame_time, frames })
    }

    fn joint(
        &mut self,
        parent: Option<usize>,
        joints: &mut Vec<Joint>,
        values: &mut usize,
    ) -> Result<(), DataError> {
        let name = self.next()?.to_string();
        self.expect("{")?;
        self.expect("OFFSET")?;
        let offset = self.vec3()?;
        let mut channels = Vec::new();
        if self.tokens.get(self.pos).is_some_and(|t| t.text.eq_ignore_ascii_case("CHANNELS")) {
            self.pos += 1;
            let n = self.number()?;
            if !(0.0..=6.0).contains(&n) || n.fract() != 0.0 {
                return Err(self.err(format!("a joint has 0 to 6 channels, not {n}")));
            }
            for _ in 0..n as usize {
                let t = self.next()?;
                channels.push(match t.to_ascii_lowercase().as_str() {
                    "xposition" => Channel::Xposition,
                    "yposition" => Channel::Yposition,
                    "zposition" => Channel::Zposition,
                    "xrotation" => Channel::Xrotation,
                    "yrotation" => Channel::Yrotation,
                    "zrotation" => Channel::Zrotation,
                    _ => {
                        self.pos -= 1;
                        return Err(self.err(format!("unknown channel `{t}`")));
                    }
                });
            }
        }
        let index = joints.len();
        joints.push(Joint {
            name,
            parent,
            offset,
            channels: channels.clone(),
            first_value: *values,
            end: None,
        });
        *values += channels.len();
        loop {
            let t = self.next()?;
            match t {
                "}" => return Ok(()),
                _ if t.eq_ignore_ascii_case("JOINT") => self.joint(Some(index), joints, values)?,
                _ if t.eq_ignore_ascii_case("End") => {
                    self.expect("Site")?;
                    self.expect("{")?;
                    self.expect("OFFSET")?;
                    joints[index].end = Some(self.vec3()?);
                    self.expect("}")?;
                }
                _ => {
                    self.pos -= 1;
                    return Err(
                        self.err(format!("expected `JOINT`, `End Site` or `}}`, found `{t}`"))
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT Knee\n {\n  OFFSET 0 -40 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 90 0 0 0 0 0 0 0\n1 90 0 90 0 0 90 0 0\n";

    #[test]
    fn a_small_file_parses_and_poses() {
        let b = Bvh::parse("small.bvh", SMALL).unwrap();
        assert_eq!(b.joints.len(), 2);
        assert_eq!(b.frames.len(), 2);
        assert!((b.fps() - 30.0).abs() < 1e-3);
        let (p, _) = b.world(0);
        assert_eq!(p[1], Vec3::new(0.0, 50.0, 0.0));
        // Frame 2: root turned 90° about Z, knee 90° about X.
        let (p, _) = b.world(1);
        assert!((p[1] - Vec3::new(41.0, 90.0, 0.0)).length() < 1e-3, "{}", p[1]);
    }

    fn err(text: &str) -> String {
        Bvh::parse("clip.bvh", text).unwrap_err().to_string()
    }

    #[test]
    fn bad_files_are_errors_that_name_the_file_and_line() {
        let truncated = &SMALL[..SMALL.len() - 10];
        assert!(
            err(truncated).contains("clip.bvh") && err(truncated).contains("frame 2"),
            "{}",
            err(truncated)
        );
        let cut = SMALL.replace("1 90 0 90 0 0 90 0 0\n", "");
        assert!(err(&cut).contains("ends after frame 1 of the 2"), "{}", err(&cut));
        let wrong = SMALL.replace("1 90 0 90 0 0 90 0 0", "1 90 0 90 0 0 90 0");
        assert!(err(&wrong).contains("declares 9 channels"), "{}", err(&wrong));
        let nan = SMALL.replace("1 90 0 90", "1 nan 0 90");
        assert!(err(&nan).contains("not a finite number"), "{}", err(&nan));
        let empty = SMALL.replace("Frames: 2", "Frames: 0");
        assert!(err(&empty).contains("at least one"), "{}", err(&empty));
        let channel =
            SMALL.replace("Xrotation Yrotation Zrotation", "Xrotation Wrotation Zrotation");
        assert!(err(&channel).contains("unknown channel `Wrotation`"));
        assert!(err("").contains("HIERARCHY") || err("").contains("truncated"));
    }
}
