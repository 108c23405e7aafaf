//! The Movemaster command language as the real clients send it: one
//! command per line, two-letter mnemonics, comma-separated arguments,
//! numbers with one decimal (MOVEMASTER.md §1–§2). Formatting here is what
//! generated files contain; parsing is what the emulator accepts.

use std::fmt;

/// Hand state carried by `MO` / `MS`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hand {
    Open,
    Closed,
}

impl Hand {
    fn letter(self) -> char {
        match self {
            Hand::Open => 'O',
            Hand::Closed => 'C',
        }
    }
}

/// A pose in the controller's units: x, y, z mm, pitch, roll degrees.
pub type Pose = [f64; 5];

/// The tool lengths `TL` takes, mm (MOVEMASTER.md: `TL mm`, 0 to 300).
pub const TOOL_LENGTH_MM: std::ops::RangeInclusive<i32> = 0..=300;

/// One command. Mnemonics in comments; (U) marks commands that no real
/// client was seen to send (MOVEMASTER.md §2).
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// `NT`: go to the mechanical origin.
    Nest,
    /// `OG`: go to the user origin.
    Origin,
    /// `NW`: erase program and positions.
    New,
    /// `RN a`: run from line a.
    Run(u32),
    /// `ER`: read the error state.
    ErrorRead,
    /// `RS`: reset the error state.
    Reset,
    /// `WH`: read the current pose.
    Where,
    /// `SP n`: speed level 0..9.
    Speed(u8),
    /// `TL mm`: tool length (integer mm, within [`TOOL_LENGTH_MM`]).
    ToolLength(i32),
    /// `GP s, r, t`: grip start force, retained force, start time.
    GripForce(u8, u8, u8),
    /// `GO`.
    GripOpen,
    /// `GC`.
    GripClose,
    /// `PD n, x, y, z, p, r`: define position n.
    PositionDefine(u32, Pose),
    /// `HE n`: store the current pose as position n.
    Here(u32),
    /// `PC n`: clear position n.
    PositionClear(u32),
    /// `MO n, O|C`: joint-interpolated move to position n.
    Move(u32, Hand),
    /// `MS n, k, O|C`: straight move to position n through k points.
    MoveStraight(u32, u32, Hand),
    /// `MP x, y, z, p, r`: move to a pose.
    MovePose(Pose),
    /// `DW dx, dy, dz`: relative Cartesian move, mm.
    Draw([f64; 3]),
    /// `TB +b, n` / `TB -b, n` (U): jump to line n if input bit b is on / off.
    TestBit { on: bool, bit: u8, line: u32 },
    /// `GT n` (U): jump to line n.
    Goto(u32),
    /// `TI n` (U): wait n × 0.1 s.
    Timer(u32),
    /// `ED` (U): end of program.
    End,
    /// `RC n` (U): repeat the lines up to the matching `NX` n times.
    Repeat(u32),
    /// `NX` (U): end of an `RC` loop.
    Next,
    /// `SC c, v` (U): set counter c to v.
    SetCounter(u8, i32),
    /// `DC c` (U): decrement counter c.
    DecrementCounter(u8),
    /// `CP c` (U): load counter c into the internal register.
    CompareCounter(u8),
    /// `NE v, n` (U): jump to line n if the internal register is not v.
    JumpNotEqual(i32, u32),
}

/// Mnemonic, whether a real client was seen to send it, and whether it may
/// only be sent immediately (never stored with a line number).
pub const MNEMONICS: &[(&str, bool, bool)] = &[
    ("NT", true, false),
    ("OG", true, false),
    ("NW", true, true),
    ("RN", true, true),
    ("ER", true, true),
    ("RS", true, true),
    ("WH", true, true),
    ("SP", true, false),
    ("TL", true, false),
    ("GP", true, false),
    ("GO", true, false),
    ("GC", true, false),
    ("PD", true, false),
    ("PC", true, false),
    ("HE", true, false),
    ("MO", true, false),
    ("MS", true, false),
    ("MP", true, false),
    ("DW", true, false),
    ("TB", false, false),
    ("GT", false, false),
    ("TI", false, false),
    ("ED", false, false),
    ("RC", false, false),
    ("NX", false, false),
    ("SC", false, false),
    ("DC", false, false),
    ("CP", false, false),
    ("NE", false, false),
];

impl Command {
    pub fn mnemonic(&self) -> &'static str {
        match self {
            Command::Nest => "NT",
            Command::Origin => "OG",
            Command::New => "NW",
            Command::Run(_) => "RN",
            Command::ErrorRead => "ER",
            Command::Reset => "RS",
            Command::Where => "WH",
            Command::Speed(_) => "SP",
            Command::ToolLength(_) => "TL",
            Command::GripForce(..) => "GP",
            Command::GripOpen => "GO",
            Command::GripClose => "GC",
            Command::PositionDefine(..) => "PD",
            Command::PositionClear(_) => "PC",
            Command::Here(_) => "HE",
            Command::Move(..) => "MO",
            Command::MoveStraight(..) => "MS",
            Command::MovePose(_) => "MP",
            Command::Draw(_) => "DW",
            Command::TestBit { .. } => "TB",
            Command::Goto(_) => "GT",
            Command::Timer(_) => "TI",
            Command::End => "ED",
            Command::Repeat(_) => "RC",
            Command::Next => "NX",
            Command::SetCounter(..) => "SC",
            Command::DecrementCounter(_) => "DC",
            Command::CompareCounter(_) => "CP",
            Command::JumpNotEqual(..) => "NE",
        }
    }

    /// Whether a real client was seen to send this command.
    pub fn verified(&self) -> bool {
        let m = self.mnemonic();
        MNEMONICS.iter().any(|(n, v, _)| *n == m && *v)
    }

    /// Program lines the controller jumps to from this command.
    pub fn jump_target(&self) -> Option<u32> {
        match self {
            Command::TestBit { line, .. }
            | Command::Goto(line)
            | Command::JumpNotEqual(_, line) => Some(*line),
            _ => None,
        }
    }
}

/// One decimal, as SW `{0.0}` and JS `toFixed(1)`; never `-0.0`.
pub fn decimal(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    format!("{r:.1}")
}

fn pose(p: &Pose) -> String {
    p.iter().map(|v| decimal(*v)).collect::<Vec<_>>().join(", ")
}

impl fmt::Display for Command {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = self.mnemonic();
        match self {
            Command::Run(a) => write!(f, "{m} {a}"),
            Command::Speed(n) => write!(f, "{m} {n}"),
            Command::ToolLength(mm) => write!(f, "{m} {mm}"),
            Command::GripForce(s, r, t) => write!(f, "{m} {s}, {r}, {t}"),
            Command::PositionDefine(n, p) => write!(f, "{m} {n}, {}", pose(p)),
            Command::PositionClear(n) | Command::Here(n) => write!(f, "{m} {n}"),
            Command::Move(n, h) => write!(f, "{m} {n}, {}", h.letter()),
            Command::MoveStraight(n, k, h) => write!(f, "{m} {n}, {k}, {}", h.letter()),
            Command::MovePose(p) => write!(f, "{m} {}", pose(p)),
            Command::Draw(d) => write!(
                f,
                "{m} {}, {}, {}",
                decimal(d[0]),
                decimal(d[1]),
                decimal(d[2])
            ),
            Command::TestBit { on, bit, line } => {
                write!(f, "{m} {}{bit}, {line}", if *on { '+' } else { '-' })
            }
            Command::Goto(n) => write!(f, "{m} {n}"),
            Command::Timer(n) | Command::Repeat(n) => write!(f, "{m} {n}"),
            Command::SetCounter(c, v) => write!(f, "{m} {c}, {v}"),
            Command::DecrementCounter(c) | Command::CompareCounter(c) => write!(f, "{m} {c}"),
            Command::JumpNotEqual(v, n) => write!(f, "{m} {v}, {n}"),
            _ => f.write_str(m),
        }
    }
}

/// Why a line does not parse, before any range or memory check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SyntaxError {
    UnknownCommand(String),
    BadArguments(String),
}

fn args(text: &str) -> Vec<&str> {
    if text.trim().is_empty() {
        Vec::new()
    } else {
        text.split(',').map(str::trim).collect()
    }
}

fn count(m: &str, a: &[&str], n: usize) -> Result<(), SyntaxError> {
    if a.len() == n {
        Ok(())
    } else {
        Err(SyntaxError::BadArguments(format!(
            "`{m}` takes {n} argument(s), found {}",
            a.len()
        )))
    }
}

fn int<T: std::str::FromStr>(m: &str, s: &str) -> Result<T, SyntaxError> {
    s.parse().map_err(|_| {
        SyntaxError::BadArguments(format!("`{m}`: `{s}` is not a whole number in range"))
    })
}

fn real(m: &str, s: &str) -> Result<f64, SyntaxError> {
    // The controller reads numbers such as `.5`, `+51` and `-88.3`.
    let v: f64 = s
        .parse()
        .map_err(|_| SyntaxError::BadArguments(format!("`{m}`: `{s}` is not a number")))?;
    if v.is_finite() && !s.contains(['e', 'E', 'i', 'n', 'N']) {
        Ok(v)
    } else {
        Err(SyntaxError::BadArguments(format!(
            "`{m}`: `{s}` is not a number"
        )))
    }
}

fn hand(m: &str, s: &str) -> Result<Hand, SyntaxError> {
    match s {
        "O" => Ok(Hand::Open),
        "C" => Ok(Hand::Closed),
        _ => Err(SyntaxError::BadArguments(format!(
            "`{m}`: the hand is `O` or `C`, not `{s}`"
        ))),
    }
}

fn reals<const N: usize>(m: &str, a: &[&str]) -> Result<[f64; N], SyntaxError> {
    let mut out = [0.0; N];
    for (o, s) in out.iter_mut().zip(a) {
        *o = real(m, s)?;
    }
    Ok(out)
}

/// Parses one command (without its line number).
pub fn parse_command(text: &str) -> Result<Command, SyntaxError> {
    let text = text.trim();
    let (m, rest) = text.split_at(text.find(' ').unwrap_or(text.len()));
    let a = args(rest);
    let c = match m {
        "NT" | "OG" | "NW" | "ER" | "RS" | "WH" | "GO" | "GC" | "ED" | "NX" => {
            count(m, &a, 0)?;
            match m {
                "NT" => Command::Nest,
                "OG" => Command::Origin,
                "NW" => Command::New,
                "ER" => Command::ErrorRead,
                "RS" => Command::Reset,
                "WH" => Command::Where,
                "GO" => Command::GripOpen,
                "GC" => Command::GripClose,
                "NX" => Command::Next,
                _ => Command::End,
            }
        }
        "RN" | "SP" | "TL" | "PC" | "GT" | "TI" | "RC" | "DC" | "CP" | "HE" => {
            count(m, &a, 1)?;
            match m {
                "RN" => Command::Run(int(m, a[0])?),
                "SP" => Command::Speed(int(m, a[0])?),
                "TL" => Command::ToolLength(int(m, a[0])?),
                "PC" => Command::PositionClear(int(m, a[0])?),
                "HE" => Command::Here(int(m, a[0])?),
                "GT" => Command::Goto(int(m, a[0])?),
                "RC" => Command::Repeat(int(m, a[0])?),
                "DC" => Command::DecrementCounter(int(m, a[0])?),
                "CP" => Command::CompareCounter(int(m, a[0])?),
                _ => Command::Timer(int(m, a[0])?),
            }
        }
        "SC" => {
            count(m, &a, 2)?;
            Command::SetCounter(int(m, a[0])?, int(m, a[1])?)
        }
        "NE" => {
            count(m, &a, 2)?;
            Command::JumpNotEqual(int(m, a[0])?, int(m, a[1])?)
        }
        "GP" => {
            count(m, &a, 3)?;
            Command::GripForce(int(m, a[0])?, int(m, a[1])?, int(m, a[2])?)
        }
        "PD" => {
            count(m, &a, 6)?;
            let p: [f64; 5] = reals(m, &a[1..])?;
            Command::PositionDefine(int(m, a[0])?, p)
        }
        "MO" => {
            count(m, &a, 2)?;
            Command::Move(int(m, a[0])?, hand(m, a[1])?)
        }
        "MS" => {
            count(m, &a, 3)?;
            Command::MoveStraight(int(m, a[0])?, int(m, a[1])?, hand(m, a[2])?)
        }
        "MP" => {
            count(m, &a, 5)?;
            Command::MovePose(reals(m, &a)?)
        }
        "DW" => {
            count(m, &a, 3)?;
            Command::Draw(reals(m, &a)?)
        }
        "TB" => {
            count(m, &a, 2)?;
            let (on, bit) = match a[0].split_at(a[0].len().min(1)) {
                ("+", b) => (true, b),
                ("-", b) => (false, b),
                _ => {
                    return Err(SyntaxError::BadArguments(
                        "`TB`: the bit needs a sign, `+b` (on) or `-b` (off)".into(),
                    ))
                }
            };
            Command::TestBit {
                on,
                bit: int(m, bit)?,
                line: int(m, a[1])?,
            }
        }
        _ => return Err(SyntaxError::UnknownCommand(m.to_string())),
    };
    Ok(c)
}
