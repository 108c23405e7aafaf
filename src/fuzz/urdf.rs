//! Robot models mutated as XML text (numbers to NaN, infinity and
//! extremes; joint limits NaN, negative, huge or crossed; attributes
//! deleted, renamed, swapped; joints and links duplicated or removed;
//! elements nested deep; long chains; entity bombs) through what `phd check
//! --robot` and `phd build` do with them, starting from the real URDFs of
//! targets/robots.
//!
//! A case fails when a stage panics, or when a model that loads breaks the
//! model's own promises (finite geometry and limits, a finite tool pose at
//! home, a finite reach), when a model that does not load lets a script
//! pass, or when `check --target movemaster` and `build` disagree.

use super::{extreme, Family, Input, Reached, Rng};
use phd_compiler::diagnostics::has_errors;
use phd_kinematics::{Chain, JointKind, RobotModel};
use phd_targets::{Profile, Robot, Script, Target};

/// A real URDF and what a script for it needs.
#[derive(Debug, Clone)]
struct Seed {
    text: String,
    /// The `robot` name a script for it gives.
    robot: String,
    /// The chain's tip when the URDF has several chains (its first).
    tip: Option<String>,
}

/// The URDFs and scripts cases are drawn from.
#[derive(Debug)]
pub struct Urdfs {
    seeds: Vec<Seed>,
    scripts: Vec<String>,
    movemaster: Profile,
}

fn script_name_of(model: &str) -> String {
    model
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

impl Urdfs {
    /// Mutations of `urdfs` (texts), each checked with one of `scripts`
    /// renamed for it.
    pub fn new(urdfs: &[String], scripts: Vec<String>) -> Urdfs {
        let seeds = urdfs
            .iter()
            .map(|text| {
                let model = RobotModel::parse(text).ok();
                let tip = model.as_ref().and_then(|m| match m.chain(None, None) {
                    Ok(_) => None,
                    Err(_) => Some(m.candidates(None).ok()?.first()?.tip_link.clone()),
                });
                Seed {
                    text: text.clone(),
                    robot: script_name_of(model.as_ref().map_or("robot", |m| m.name())),
                    tip,
                }
            })
            .collect();
        Urdfs {
            seeds,
            scripts,
            movemaster: Profile::rv_m1(),
        }
    }

    /// How many URDFs cases start from.
    pub fn seeds(&self) -> usize {
        self.seeds.len()
    }
}

/// `script` with its `robot` line naming `robot`.
fn renamed(script: &str, robot: &str) -> String {
    script
        .lines()
        .map(|l| match l.trim_start().strip_prefix("robot ") {
            Some(_) => format!("  robot {robot}"),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

impl Family for Urdfs {
    fn name(&self) -> &'static str {
        "urdf"
    }

    /// The mutated URDF, the script, and the tip link (empty: none).
    fn input(&self, rng: &mut Rng) -> Input {
        let seed = &self.seeds[rng.below(self.seeds.len())];
        let mut text = seed.text.clone();
        for _ in 0..[1, 1, 1, 2, 3][rng.below(5)] {
            text = mutate_once(&text, rng);
        }
        let script = renamed(&self.scripts[rng.below(self.scripts.len())], &seed.robot);
        vec![
            ("robot.urdf".into(), text),
            ("task.phd".into(), script),
            ("tip".into(), seed.tip.clone().unwrap_or_default()),
        ]
    }

    fn exercise(&self, input: &Input) -> Result<Reached, String> {
        let (urdf, script, tip) = (&input[0].1, &input[1].1, &input[2].1);
        let tip = (!tip.is_empty()).then_some(tip.as_str());
        let mut reached = Reached::new();
        let chain = RobotModel::from_urdf_str(urdf, None, tip);
        if let Ok(chain) = &chain {
            reached.push("model loaded");
            chain_is_sound(chain)?;
        }
        let robot = Robot {
            urdf,
            origin: "robot.urdf",
            base: None,
            tip,
        };
        let script = Script {
            name: "task.phd",
            source: script,
        };
        let lcm = phd_targets::check(script, Some(robot), Some(&Target::lcm()));
        let _ = phd_compiler::diagnostics::render_all(&lcm, "task.phd", script.source, false);
        if !has_errors(&lcm) {
            if let Err(e) = &chain {
                return Err(format!(
                    "a model that does not load lets a script pass: {e}"
                ));
            }
            reached.push("checked clean");
        }
        // `phd check --target movemaster` refuses a script for another
        // robot before checking it; only the RV-M1's reach this stage.
        if !script
            .source
            .contains(&format!("robot {}\n", self.movemaster.robot))
        {
            return Ok(reached);
        }
        let mvm = Target::Movemaster(self.movemaster.clone());
        let checked = !has_errors(&phd_targets::check(script, Some(robot), Some(&mvm)));
        match (phd_targets::build(script, robot, &self.movemaster), checked) {
            (Ok(_), true) => reached.push("built"),
            (Err(_), false) => {}
            (Ok(_), false) => return Err("built although check --target movemaster fails".into()),
            (Err(_), true) => return Err("check --target movemaster passes but build fails".into()),
        }
        Ok(reached)
    }
}

/// What a loaded chain promises its users: finite joint frames, axes and
/// limits (infinite only for a continuous joint), positive finite speed
/// and effort limits where given, and a finite tool pose and reach.
fn chain_is_sound(chain: &Chain) -> Result<(), String> {
    for j in chain.joints() {
        let origin = j.origin.to_homogeneous();
        let bounded = j.kind != JointKind::Continuous;
        let problem = if origin.iter().any(|v| !v.is_finite()) {
            Some("a non-finite origin")
        } else if j.axis.iter().any(|v| !v.is_finite()) {
            Some("a non-finite axis")
        } else if j.lower.is_nan() || j.upper.is_nan() || j.lower > j.upper {
            Some("NaN or crossed limits")
        } else if bounded && !(j.lower.is_finite() && j.upper.is_finite()) {
            Some("infinite limits")
        } else if j
            .velocity_limit
            .is_some_and(|v| !(v.is_finite() && v > 0.0))
        {
            Some("a velocity limit not positive and finite")
        } else if j.effort_limit.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
            Some("an effort limit not positive and finite")
        } else {
            None
        };
        if let Some(p) = problem {
            return Err(format!("the model loads with {p} at joint {:?}", j.name));
        }
    }
    let home = chain.home();
    let pose = chain.tool_pose_mm(&home).to_homogeneous();
    if home.iter().chain(pose.iter()).any(|v| !v.is_finite()) {
        return Err(format!(
            "the model loads but its tool pose at home {home:?} is not finite"
        ));
    }
    if !chain.reach_mm().is_finite() {
        return Err("the model loads with an infinite reach".into());
    }
    Ok(())
}

/// Byte ranges of every attribute value (between the quotes of `="…"`).
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find("=\"") {
        let start = from + i + 2;
        let Some(len) = text[start..].find('"') else {
            break;
        };
        out.push((start, start + len));
        from = start + len + 1;
    }
    out
}

/// Byte ranges of the elements `<tag …/>` or `<tag …>…</tag>` (not nested
/// in themselves, as joints and links are not).
fn elements(text: &str, tag: &str) -> Vec<(usize, usize)> {
    let open = format!("<{tag}");
    let close = format!("</{tag}>");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find(&open) {
        let start = from + i;
        let after = start + open.len();
        if !text[after..].starts_with([' ', '>', '/', '\n', '\t']) {
            from = after;
            continue;
        }
        let Some(gt) = text[after..].find('>') else {
            break;
        };
        let head_end = after + gt + 1;
        let end = if text[..head_end].ends_with("/>") {
            head_end
        } else {
            match text[head_end..].find(&close) {
                Some(c) => head_end + c + close.len(),
                None => break,
            }
        };
        out.push((start, end));
        from = end;
    }
    out
}

fn splice(text: &str, (a, b): (usize, usize), with: &str) -> String {
    format!("{}{with}{}", &text[..a], &text[b..])
}

/// A random char boundary of `text`.
fn boundary(text: &str, rng: &mut Rng) -> usize {
    let mut at = rng.below(text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

const LIMIT_VALUES: &[&str] = &[
    "NaN", "-1", "-0.5", "0", "-0", "1e308", "-1e308", "inf", "-inf", "1e-300", "7",
];
const JOINT_TYPES: &[&str] = &[
    "fixed",
    "revolute",
    "continuous",
    "prismatic",
    "floating",
    "planar",
    "spherical",
    "",
    "REVOLUTE",
];
const GARBAGE: &[&str] = &[
    "", " ", "a b c", "1 2", "1 2 3 4", "1,2,3", "&amp;", "é", "0x10",
];
const NESTING: &[usize] = &[8, 63, 64, 65, 200, 5_000, 20_000];

/// One random edit of a URDF's text.
fn mutate_once(text: &str, rng: &mut Rng) -> String {
    let values = attribute_values(text);
    if values.is_empty() {
        return text.to_string();
    }
    let value = values[rng.below(values.len())];
    match rng.below(14) {
        0..=2 => number(text, &values, rng),
        3 | 4 => limit(text, rng).unwrap_or_else(|| number(text, &values, rng)),
        5 => attribute_removed(text, value),
        6 => {
            let (a, b) = values[rng.below(values.len())];
            splice(text, value, &text[a..b].to_string())
        }
        7 => splice(text, value, rng.pick(GARBAGE)),
        8 => nested(text, rng),
        9 => element_edit(text, rng),
        10 => joint_type(text, rng),
        11 => long_chain(text, rng),
        12 => xml_oddity(text, rng),
        _ => {
            let a = boundary(text, rng);
            let b = (a + rng.below(24)).min(text.len());
            let mut b = b;
            while !text.is_char_boundary(b) {
                b -= 1;
            }
            splice(text, (a, b), "")
        }
    }
}

/// A number inside an attribute value set to an extreme or non-finite.
fn number(text: &str, values: &[(usize, usize)], rng: &mut Rng) -> String {
    let numeric: Vec<_> = values
        .iter()
        .filter(|(a, b)| text[*a..*b].chars().any(|c| c.is_ascii_digit()))
        .collect();
    let Some(&&(a, b)) = numeric.get(rng.below(numeric.len())) else {
        return text.to_string();
    };
    let mut parts: Vec<String> = text[a..b].split_whitespace().map(str::to_string).collect();
    if parts.is_empty() {
        return text.to_string();
    }
    let i = rng.below(parts.len());
    parts[i] = extreme(rng).to_string();
    splice(text, (a, b), &parts.join(" "))
}

/// A joint limit (lower, upper, velocity or effort) set to NaN, a negative,
/// a huge or an infinite value, or lower and upper crossed.
fn limit(text: &str, rng: &mut Rng) -> Option<String> {
    let limits = elements(text, "limit");
    let (a, b) = *limits.get(rng.below(limits.len()))?;
    let tag = &text[a..b];
    let attr = rng.pick(&["lower", "upper", "velocity", "effort", "crossed"]);
    if attr == "crossed" {
        let lower = attr_value(tag, "lower")?;
        let upper = attr_value(tag, "upper")?;
        let crossed = tag
            .replacen(&format!("lower=\"{lower}\""), "lower=\"@U\"", 1)
            .replacen(
                &format!("upper=\"{upper}\""),
                &format!("upper=\"{lower}\""),
                1,
            )
            .replacen("lower=\"@U\"", &format!("lower=\"{upper}\""), 1);
        return Some(splice(text, (a, b), &crossed));
    }
    let value = rng.pick(LIMIT_VALUES);
    let edited = match attr_value(tag, attr) {
        Some(old) => tag.replacen(
            &format!("{attr}=\"{old}\""),
            &format!("{attr}=\"{value}\""),
            1,
        ),
        None => tag.replacen("<limit", &format!("<limit {attr}=\"{value}\""), 1),
    };
    Some(splice(text, (a, b), &edited))
}

fn attr_value<'a>(tag: &'a str, attr: &str) -> Option<&'a str> {
    let key = format!("{attr}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// The attribute holding `value`, removed (its name, `=` and quotes).
fn attribute_removed(text: &str, (a, b): (usize, usize)) -> String {
    let name_start = text[..a - 2]
        .rfind(|c: char| c.is_whitespace())
        .map_or(a - 2, |i| i + 1);
    splice(text, (name_start, b + 1), "")
}

/// Empty elements nested deep at a tag boundary.
fn nested(text: &str, rng: &mut Rng) -> String {
    let depth = NESTING[rng.below(NESTING.len())];
    let at = text
        .match_indices("\n  <")
        .map(|(i, _)| i + 1)
        .nth(rng.below(16))
        .unwrap_or(0);
    let deep = format!("{}{}", "<a>".repeat(depth), "</a>".repeat(depth));
    splice(text, (at, at), &deep)
}

/// A joint or link duplicated (same name), removed, or repeated many times.
fn element_edit(text: &str, rng: &mut Rng) -> String {
    let tag = rng.pick(&["joint", "link"]);
    let found = elements(text, tag);
    let Some(&(a, b)) = found.get(rng.below(found.len())) else {
        return text.to_string();
    };
    let element = &text[a..b];
    match rng.below(4) {
        0 => splice(text, (a, b), ""),
        1 => splice(
            text,
            (b, b),
            &format!("\n{}", element.repeat(1 + rng.below(500))),
        ),
        _ => splice(text, (b, b), &format!("\n{element}")),
    }
}

fn joint_type(text: &str, rng: &mut Rng) -> String {
    let found: Vec<_> = text.match_indices("type=\"").map(|(i, _)| i + 6).collect();
    let Some(&start) = found.get(rng.below(found.len())) else {
        return text.to_string();
    };
    let end = start + text[start..].find('"').unwrap_or(0);
    splice(text, (start, end), rng.pick(JOINT_TYPES))
}

/// A chain of `n` more joints (revolute or fixed) from the last link.
fn long_chain(text: &str, rng: &mut Rng) -> String {
    let Some(end) = text.rfind("</robot>") else {
        return text.to_string();
    };
    let last = elements(text, "link")
        .last()
        .and_then(|&(a, b)| attr_value(&text[a..b], "name").map(str::to_string))
        .unwrap_or_else(|| "base_link".into());
    // A 20 000-joint chain once took minutes; most chains are short so
    // that most cases stay fast.
    let n = match rng.below(20) {
        0 => 20_000,
        1 => 5_000,
        2..=5 => 1_000,
        6..=11 => 100,
        _ => 10,
    };
    let kind = if rng.one_in(2) { "revolute" } else { "fixed" };
    let mut added = String::new();
    let mut parent = last;
    for i in 0..n {
        let child = format!("fz_{i}");
        added.push_str(&format!(
            "<link name=\"{child}\"/>\n<joint name=\"fzj_{i}\" type=\"{kind}\">\n  <parent link=\"{parent}\"/>\n  <child link=\"{child}\"/>\n  <origin xyz=\"0 0 0.01\" rpy=\"0 0 0\"/>\n  <axis xyz=\"0 0 1\"/>\n  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n</joint>\n"
        ));
        parent = child;
    }
    splice(text, (end, end), &added)
}

/// XML the reader must survive: an entity bomb, a comment or CDATA at a
/// random place, a byte-order mark, a duplicated attribute.
fn xml_oddity(text: &str, rng: &mut Rng) -> String {
    let at = boundary(text, rng);
    match rng.below(5) {
        0 => {
            let bomb = "<!DOCTYPE robot [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\"><!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\"><!ENTITY f \"&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;\">]>\n";
            let body = text.replacen("<robot name=\"", "<robot name=\"&f;", 1);
            match body.find("<robot") {
                Some(r) => splice(&body, (r, r), bomb),
                None => body,
            }
        }
        1 => splice(text, (at, at), "<!-- a -- comment -->"),
        2 => splice(text, (at, at), "<![CDATA[ <joint> ]]>"),
        3 => format!("\u{feff}{text}"),
        _ => text.replacen("<limit ", "<limit lower=\"0\" ", 1),
    }
}
