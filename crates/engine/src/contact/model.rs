//! Which contact model is active, and its options, as read from a script.
//!
//! `pair_style gran` and `fix wall/gran` select a model by the keyword/name
//! pairs of LIGGGHTS 3.8.0, which must come in this order (each optional
//! except that at least the normal model must be given here):
//!
//! ```text
//! model hertz|hooke|hertz/stiffness|hooke/stiffness|hooke/hysteresis
//! tangential off|no_history|history       (default off)
//! cohesion off|sjkr                        (default off)
//! rolling_friction off|cdt|epsd2           (default off)
//! surface default                          (default default)
//! ```
//!
//! followed by option keywords, each with the value `on` or `off`, in any
//! order (a repeated option takes the last value, as in LIGGGHTS, and warns:
//! see [`ContactModel::parse_with`]):
//!
//! | option | models | default | effect |
//! |---|---|---|---|
//! | `tangential_damping` | every normal model | on | tangential dashpot `gamma_t` |
//! | `limitForce` | hertz, hooke, hertz/stiffness, hooke/stiffness | off | clamp a negative (attractive) `F_n` to 0 |
//! | `ktToKnUser` | hooke | off | `k_t = 2/7 k_n` instead of `k_t = k_n` |
//! | `viscous` | hooke, hooke/hysteresis | off | restitution from the local Stokes number |
//! | `absolute_damping` | hooke/stiffness | off | `gamman_abs`, `gammat_abs` are the dashpots themselves, not per unit of `m*` |
//! | `tangential_reduce` | sjkr | off | cohesion enters the Coulomb limit |
//! | `torsionTorque` | cdt, epsd2 | off | keep the torsional part of the rolling torque |
//!
//! For `pair_style gran` the options follow the model names directly; for
//! `fix wall/gran` LIGGGHTS requires them after the wall keywords
//! (`primitive ...`, `shear ...`), so a wall calls [`ContactModel::parse_with`]
//! for the names, reads its own keywords, then [`ContactModel::parse_options`],
//! all with one [`Seen`], so that an option given twice anywhere on the line warns.
//!
//! LIGGGHTS 3.8.0 accepts `limitForce` and `ktToKnUser` after `model hooke/hysteresis`
//! (that model inherits hooke's option list) but its force ignores both (measured: no
//! clamp, `k_t = k_n`); granroast refuses them there rather than accept and ignore them.

use crate::error::Result;
use crate::script::cursor::Seen;
use crate::script::Args;

/// The normal force model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    /// Hertz/Mindlin with damping from the restitution coefficient.
    Hertz,
    /// Linear spring with stiffness from the characteristic velocity.
    Hooke,
    /// Hertz with user-given stiffness and damping per type pair (`kn`, `kt`, `gamman`,
    /// `gammat`), scaled by `sqrt(R* delta_n)`.
    HertzStiffness,
    /// Linear spring-dashpot with user-given `kn`, `kt`, `gamman`, `gammat` per type pair.
    HookeStiffness,
    /// Hooke loading with a stiffer unloading branch and adhesion (maximum overlap kept
    /// as contact history).
    HookeHysteresis,
}

impl NormalKind {
    /// The model's name after `model`, as in a script.
    pub fn name(self) -> &'static str {
        match self {
            NormalKind::Hertz => "hertz",
            NormalKind::Hooke => "hooke",
            NormalKind::HertzStiffness => "hertz/stiffness",
            NormalKind::HookeStiffness => "hooke/stiffness",
            NormalKind::HookeHysteresis => "hooke/hysteresis",
        }
    }

    /// Whether the normal force grows linearly with the overlap (LIGGGHTS'
    /// `stressStrainExponent` 1: hooke, hooke/stiffness, hooke/hysteresis; hertz and
    /// hertz/stiffness have 1.5). The heat fix's `area_correction` depends on it.
    pub fn is_linear(self) -> bool {
        matches!(
            self,
            NormalKind::Hooke | NormalKind::HookeStiffness | NormalKind::HookeHysteresis
        )
    }
}

/// The tangential (friction) model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialKind {
    /// No tangential force.
    Off,
    /// Coulomb-limited viscous friction, no history.
    NoHistory,
    /// Coulomb-limited spring (shear history) plus dashpot.
    History,
}

/// The cohesion model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CohesionKind {
    /// No cohesion.
    Off,
    /// Simplified JKR: force proportional to the contact area.
    Sjkr,
}

/// The rolling friction model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingKind {
    /// No rolling resistance.
    Off,
    /// Constant directional torque.
    Cdt,
    /// Elastic-plastic spring-dashpot (spring part only), with history.
    Epsd2,
}

/// The on/off options of the models (see the module table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// `tangential_damping` (default on).
    pub tangential_damping: bool,
    /// `limitForce` (default off).
    pub limit_force: bool,
    /// `ktToKnUser` (hooke, default off).
    pub kt_to_kn: bool,
    /// `viscous` (hooke, default off).
    pub viscous: bool,
    /// `tangential_reduce` (sjkr, default off).
    pub tangential_reduce: bool,
    /// `torsionTorque` (cdt, epsd2, default off).
    pub torsion_torque: bool,
    /// `absolute_damping` (hooke/stiffness, default off).
    pub absolute_damping: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tangential_damping: true,
            limit_force: false,
            kt_to_kn: false,
            viscous: false,
            tangential_reduce: false,
            torsion_torque: false,
            absolute_damping: false,
        }
    }
}

/// A complete contact model: the four sub-models and their options.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ContactModel {
    /// Normal model.
    pub normal: NormalKind,
    /// Tangential model.
    pub tangential: TangentialKind,
    /// Cohesion model.
    pub cohesion: CohesionKind,
    /// Rolling friction model.
    pub rolling: RollingKind,
    /// Options.
    pub options: Options,
}

const NORMAL_OK: &[&str] = &[
    "hertz",
    "hooke",
    "hertz/stiffness",
    "hooke/stiffness",
    "hooke/hysteresis",
];
const NORMAL_LIGGGHTS: &[&str] = &[
    "edinburgh",
    "edinburgh/stiffness",
    "luding",
    "thornton_ning",
    "jkr",
    "off",
    "custom",
];
const TANGENTIAL_OK: &[&str] = &["off", "no_history", "history"];
const TANGENTIAL_LIGGGHTS: &[&str] = &["tan_luding", "custom"];
const COHESION_OK: &[&str] = &["off", "sjkr"];
const COHESION_LIGGGHTS: &[&str] = &[
    "sjkr2",
    "easo/capillary/viscous",
    "washino/capillary/viscous",
    "bond",
    "custom",
];
const ROLLING_OK: &[&str] = &["off", "cdt", "epsd2"];
const ROLLING_LIGGGHTS: &[&str] = &["epsd", "epsd3", "luding", "custom"];
const SURFACE_OK: &[&str] = &["default"];
const SURFACE_LIGGGHTS: &[&str] = &["multicontact", "superquadric", "custom"];

/// Option keywords of LIGGGHTS models that granroast does not implement.
const OPTIONS_LIGGGHTS: &[&str] = &[
    "heating_normal_hertz",
    "heating_normal_hooke",
    "heating_tangential_history",
    "heating_tracking",
    "computeElasticPotential",
    "computeDissipatedEnergy",
    "disableNormalWhenBonded",
    "disableTangentialWhenBonded",
];

/// Model names after the keyword: which are accepted, which exist in LIGGGHTS only.
struct Slot {
    keyword: &'static str,
    ok: &'static [&'static str],
    liggghts: &'static [&'static str],
}

impl Slot {
    /// Read the name after `keyword` (already consumed).
    /// How the slot is named in messages: "model" or "tangential model", ...
    fn label(&self) -> String {
        if self.keyword == "model" {
            "model".to_string()
        } else {
            format!("{} model", self.keyword)
        }
    }

    fn read<'a>(&self, args: &mut Args<'a>) -> Result<&'a str> {
        let what = format!("{} model ({})", self.keyword, self.ok.join(", "));
        let name = args.str(&what)?;
        if self.ok.contains(&name) {
            return Ok(name);
        }
        if self.liggghts.contains(&name) {
            return Err(args.error_last(format!(
                "{} '{name}' is not supported yet by granroast: supported are {}",
                self.label(),
                self.ok.join(", ")
            )));
        }
        Err(args.error_last(format!(
            "unknown {} '{name}': expected one of {}",
            self.label(),
            self.ok.join(", ")
        )))
    }
}

const SLOTS: [Slot; 5] = [
    Slot {
        keyword: "model",
        ok: NORMAL_OK,
        liggghts: NORMAL_LIGGGHTS,
    },
    Slot {
        keyword: "tangential",
        ok: TANGENTIAL_OK,
        liggghts: TANGENTIAL_LIGGGHTS,
    },
    Slot {
        keyword: "cohesion",
        ok: COHESION_OK,
        liggghts: COHESION_LIGGGHTS,
    },
    Slot {
        keyword: "rolling_friction",
        ok: ROLLING_OK,
        liggghts: ROLLING_LIGGGHTS,
    },
    Slot {
        keyword: "surface",
        ok: SURFACE_OK,
        liggghts: SURFACE_LIGGGHTS,
    },
];

impl ContactModel {
    /// Parse `model ... [tangential ...] [cohesion ...] [rolling_friction ...]
    /// [surface ...]` and the option keywords that follow, stopping before the
    /// first word that is neither (e.g. `primitive` of `fix wall/gran`). An option
    /// given twice takes its last value; the warning about it is dropped here: use
    /// [`ContactModel::parse_with`] to show it.
    pub fn parse(args: &mut Args) -> Result<ContactModel> {
        ContactModel::parse_with(args, &mut Seen::new())
    }

    /// [`ContactModel::parse`], noting the option keywords in `seen`, whose warnings
    /// (an option given twice) the caller shows.
    pub fn parse_with(args: &mut Args, seen: &mut Seen) -> Result<ContactModel> {
        let mut m = ContactModel {
            normal: NormalKind::Hertz,
            tangential: TangentialKind::Off,
            cohesion: CohesionKind::Off,
            rolling: RollingKind::Off,
            options: Options::default(),
        };
        if args.peek_str() != Some("model") {
            return Err(args.error_next(
                "expected 'model hertz' (or hooke, hertz/stiffness, hooke/stiffness, hooke/hysteresis) to select the granular contact model",
            ));
        }
        let mut next_slot = 0;
        while let Some(word) = args.peek_str() {
            let Some(slot) = SLOTS.iter().position(|s| s.keyword == word) else {
                break;
            };
            if slot + 1 == next_slot {
                return Err(args.error_next(format!(
                    "'{word}' is given twice: LIGGGHTS reads each of model, tangential, cohesion, rolling_friction, surface once, in this order (and stops here with 'wrong keyword order')"
                )));
            }
            if slot < next_slot {
                return Err(args.error_next(format!(
                    "'{word}' must come before '{}': LIGGGHTS reads model, tangential, cohesion, rolling_friction, surface in this order",
                    SLOTS[next_slot - 1].keyword
                )));
            }
            args.eat(word);
            let name = SLOTS[slot].read(args)?;
            match slot {
                0 => {
                    m.normal = match name {
                        "hertz" => NormalKind::Hertz,
                        "hooke" => NormalKind::Hooke,
                        "hertz/stiffness" => NormalKind::HertzStiffness,
                        "hooke/stiffness" => NormalKind::HookeStiffness,
                        _ => NormalKind::HookeHysteresis,
                    }
                }
                1 => {
                    m.tangential = match name {
                        "off" => TangentialKind::Off,
                        "no_history" => TangentialKind::NoHistory,
                        _ => TangentialKind::History,
                    }
                }
                2 => {
                    m.cohesion = match name {
                        "off" => CohesionKind::Off,
                        _ => CohesionKind::Sjkr,
                    }
                }
                3 => {
                    m.rolling = match name {
                        "off" => RollingKind::Off,
                        "cdt" => RollingKind::Cdt,
                        _ => RollingKind::Epsd2,
                    }
                }
                _ => {}
            }
            next_slot = slot + 1;
        }
        m.parse_options(args, seen)?;
        Ok(m)
    }

    /// Parse option keywords (`limitForce on` ...) until a word that is not
    /// an option keyword. An option that exists in LIGGGHTS but not for the
    /// selected models is an error, as in LIGGGHTS. Each option is noted in `seen`.
    pub fn parse_options(&mut self, args: &mut Args, seen: &mut Seen) -> Result<()> {
        while let Some(word) = args.peek_str() {
            if OPTIONS_LIGGGHTS.contains(&word) {
                return Err(args.error_next(format!(
                    "model option '{word}' is not supported yet by granroast"
                )));
            }
            let normal = self.normal;
            let hysteresis = normal == NormalKind::HookeHysteresis;
            let hooke = normal == NormalKind::Hooke;
            let sjkr = self.cohesion == CohesionKind::Sjkr;
            let rolling = self.rolling != RollingKind::Off;
            let (applies, needs) = match word {
                "tangential_damping" => (true, "every normal model"),
                "limitForce" => (
                    !hysteresis,
                    "model hertz, hooke, hertz/stiffness or hooke/stiffness",
                ),
                "ktToKnUser" => (hooke, "model hooke"),
                "viscous" => (hooke || hysteresis, "model hooke or hooke/hysteresis"),
                "absolute_damping" => (
                    normal == NormalKind::HookeStiffness,
                    "model hooke/stiffness",
                ),
                "tangential_reduce" => (sjkr, "cohesion sjkr"),
                "torsionTorque" => (rolling, "rolling_friction cdt or epsd2"),
                _ => return Ok(()),
            };
            if hysteresis && matches!(word, "limitForce" | "ktToKnUser") {
                return Err(args.error_next(format!(
                    "option '{word}' has no effect with model hooke/hysteresis: LIGGGHTS 3.8.0 accepts it there but its force ignores it; remove it"
                )));
            }
            if !applies {
                return Err(args.error_next(format!(
                    "option '{word}' belongs to {needs}, which is not selected"
                )));
            }
            let at = args.position();
            args.eat(word);
            let value = on_off(args, word)?;
            seen.given(args, at);
            let o = &mut self.options;
            match word {
                "tangential_damping" => o.tangential_damping = value,
                "limitForce" => o.limit_force = value,
                "ktToKnUser" => o.kt_to_kn = value,
                "viscous" => o.viscous = value,
                "absolute_damping" => o.absolute_damping = value,
                "tangential_reduce" => o.tangential_reduce = value,
                _ => o.torsion_torque = value,
            }
        }
        Ok(())
    }

    /// Number of f64 history values per contact: 3 for `tangential history`
    /// (the shear displacement) plus 3 for `rolling_friction epsd2` (the
    /// rolling spring torque) plus 1 for `model hooke/hysteresis` (the maximum
    /// overlap), in this order.
    pub fn history_len(&self) -> usize {
        self.hysteresis_offset() + usize::from(self.normal == NormalKind::HookeHysteresis)
    }

    /// Where the maximum overlap of `model hooke/hysteresis` is kept in the history
    /// slice: after the shear and rolling values, so that their places do not depend on
    /// the normal model.
    pub(crate) fn hysteresis_offset(&self) -> usize {
        let t = if self.tangential == TangentialKind::History {
            3
        } else {
            0
        };
        let r = if self.rolling == RollingKind::Epsd2 {
            3
        } else {
            0
        };
        t + r
    }

    /// Where the rolling history starts in the history slice.
    pub(crate) fn rolling_offset(&self) -> usize {
        if self.tangential == TangentialKind::History {
            3
        } else {
            0
        }
    }

    /// The model as it would be written in a script, e.g.
    /// `model hertz tangential history`.
    pub fn describe(&self) -> String {
        let mut s = format!("model {}", self.normal.name());
        s.push_str(match self.tangential {
            TangentialKind::Off => "",
            TangentialKind::NoHistory => " tangential no_history",
            TangentialKind::History => " tangential history",
        });
        if self.cohesion == CohesionKind::Sjkr {
            s.push_str(" cohesion sjkr");
        }
        s.push_str(match self.rolling {
            RollingKind::Off => "",
            RollingKind::Cdt => " rolling_friction cdt",
            RollingKind::Epsd2 => " rolling_friction epsd2",
        });
        s
    }
}

/// `on` or `off` (LIGGGHTS accepts nothing else for model options).
fn on_off(args: &mut Args, what: &str) -> Result<bool> {
    let w = args.str(&format!("on or off after '{what}'"))?;
    match w {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(args.error_last(format!(
            "expected 'on' or 'off' after '{what}', found '{w}'"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::lexer::{logical_lines, parse_line, Substitution};
    use crate::script::Line;

    fn line(src: &str) -> Line {
        let raw = logical_lines("in.t", src);
        let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
        parse_line(&raw[0], &mut s).unwrap()
    }

    fn parse(src: &str) -> Result<(ContactModel, Option<String>)> {
        let l = line(src);
        let mut a = Args::new(&l, 0);
        let m = ContactModel::parse(&mut a)?;
        Ok((m, a.peek_str().map(String::from)))
    }

    #[test]
    fn full_model_line() {
        let (m, rest) =
            parse("model hooke tangential history cohesion sjkr rolling_friction epsd2 limitForce on viscous off")
                .unwrap();
        assert_eq!(m.normal, NormalKind::Hooke);
        assert_eq!(m.tangential, TangentialKind::History);
        assert_eq!(m.cohesion, CohesionKind::Sjkr);
        assert_eq!(m.rolling, RollingKind::Epsd2);
        assert!(m.options.limit_force && m.options.tangential_damping);
        assert_eq!(m.history_len(), 6);
        assert_eq!(m.rolling_offset(), 3);
        assert!(rest.is_none());
    }

    #[test]
    fn stiffness_and_hysteresis_models() {
        let (m, _) = parse("model hooke/stiffness tangential history absolute_damping on").unwrap();
        assert_eq!(m.normal, NormalKind::HookeStiffness);
        assert!(m.options.absolute_damping);
        assert_eq!(m.history_len(), 3);
        assert_eq!(m.describe(), "model hooke/stiffness tangential history");
        let (m, _) = parse("model hertz/stiffness limitForce on").unwrap();
        assert_eq!(m.normal, NormalKind::HertzStiffness);
        assert!(!m.normal.is_linear() && NormalKind::HookeStiffness.is_linear());
        let (m, _) =
            parse("model hooke/hysteresis tangential history rolling_friction epsd2 viscous on")
                .unwrap();
        assert_eq!(m.normal, NormalKind::HookeHysteresis);
        assert_eq!((m.history_len(), m.hysteresis_offset()), (7, 6));
        let (m, _) = parse("model hooke/hysteresis").unwrap();
        assert_eq!((m.history_len(), m.hysteresis_offset()), (1, 0));
        let e = parse("model hooke/hysteresis ktToKnUser on").unwrap_err();
        assert!(e.message.contains("no effect"), "{}", e.message);
        let e = parse("model hertz/stiffness absolute_damping on").unwrap_err();
        assert!(e.message.contains("model hooke/stiffness"), "{}", e.message);
    }

    #[test]
    fn stops_at_foreign_word() {
        let (m, rest) = parse("model hertz tangential history primitive type 1 zplane 0").unwrap();
        assert_eq!(m.describe(), "model hertz tangential history");
        assert_eq!(rest.as_deref(), Some("primitive"));
        let (m, _) = parse("model hertz").unwrap();
        assert_eq!(m.tangential, TangentialKind::Off);
        assert_eq!(m.history_len(), 0);
    }

    #[test]
    fn an_option_given_twice_keeps_the_last_and_warns() {
        let l = line(
            "model hertz tangential history limitForce on tangential_damping off limitForce off",
        );
        let mut a = Args::new(&l, 0);
        let mut seen = Seen::new();
        let m = ContactModel::parse_with(&mut a, &mut seen).unwrap();
        assert!(!m.options.limit_force && !m.options.tangential_damping);
        let w = seen.take_warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with("in.t:1:69: limitForce is given twice (first at column 32); the last value, off, is used, as in LIGGGHTS\n"),
            "{w:?}"
        );
    }

    #[test]
    fn errors_name_the_problem() {
        let e = parse("model edinburgh").unwrap_err();
        assert!(
            e.message.contains("not supported yet by granroast"),
            "{}",
            e.message
        );
        let e = parse("model hartz").unwrap_err();
        assert!(e.message.contains("hertz, hooke"), "{}", e.message);
        let e = parse("model hertz rolling_friction cdt tangential history").unwrap_err();
        assert!(e.message.contains("order"), "{}", e.message);
        let e = parse("model hertz tangential history tangential no_history").unwrap_err();
        assert!(
            e.message.starts_with("'tangential' is given twice"),
            "{}",
            e.message
        );
        assert_eq!(e.span.unwrap().col, 32);
        let e = parse("model hertz viscous on").unwrap_err();
        assert!(e.message.contains("model hooke"), "{}", e.message);
        let e = parse("model hertz limitForce yes").unwrap_err();
        assert!(e.message.contains("'on' or 'off'"), "{}", e.message);
        let e = parse("model hertz computeElasticPotential on").unwrap_err();
        assert!(e.message.contains("not supported yet"), "{}", e.message);
        let e = parse("tangential history").unwrap_err();
        assert!(e.message.contains("model hertz"), "{}", e.message);
        let e = parse("model hertz rolling_friction epsd").unwrap_err();
        assert!(e.message.contains("not supported yet"), "{}", e.message);
    }
}
