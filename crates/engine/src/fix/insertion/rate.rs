//! The amount and rate keywords of the insertion fixes that insert at a rate
//! (`insert/rate/region`, `insert/stream`): `nparticles N|INF` or `mass M|INF`, and
//! `particlerate R` or `massrate R`. One of each pair is required; the other one of the
//! pair too is an error ("give only one of ..."), the same one again keeps its last value
//! (the parser's `Seen` warns).

use crate::error::{InputError, Result, Span};
use crate::script::Args;

/// How much to insert in total (`None`: no end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Amount {
    /// `nparticles N|INF`.
    Particles(Option<usize>),
    /// `mass M|INF`.
    Mass(Option<f64>),
}

/// How fast.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rate {
    /// `particlerate R` (particles per time).
    Particles(f64),
    /// `massrate R` (mass per time).
    Mass(f64),
}

/// The keywords as read so far.
#[derive(Clone, Debug, Default)]
pub struct RateKeywords {
    /// `nparticles` or `mass`.
    pub amount: Option<Amount>,
    /// `particlerate` or `massrate`, with the span of its value.
    pub rate: Option<(Rate, Span)>,
    /// Where both of a pair were given, and which pair.
    twice: Option<(Span, &'static str)>,
}

/// `INF`, or what `read` reads.
fn inf_or<T>(
    args: &mut Args,
    what: &str,
    read: impl Fn(&mut Args) -> Result<T>,
) -> Result<Option<T>> {
    if args.peek_str() == Some("INF") {
        args.word(what)?;
        Ok(None)
    } else {
        read(args).map(Some)
    }
}

impl RateKeywords {
    /// Read keyword `kw` (its word just taken) if it is one of these; whether it was.
    pub fn parse(&mut self, kw: &str, args: &mut Args) -> Result<bool> {
        match kw {
            "nparticles" | "mass" => {
                let a = if kw == "nparticles" {
                    Amount::Particles(inf_or(args, "nparticles", |a| {
                        a.positive("nparticles (a number or INF)")
                    })?)
                } else {
                    Amount::Mass(inf_or(args, "mass", |a| {
                        a.f64_where("mass (a number or INF)", "positive", |v| v > 0.0)
                    })?)
                };
                let other =
                    |prev: &Amount| std::mem::discriminant(prev) != std::mem::discriminant(&a);
                if self.amount.as_ref().is_some_and(other) && self.twice.is_none() {
                    self.twice = Some((args.last().span.clone(), "nparticles and mass"));
                }
                self.amount = Some(a);
            }
            "particlerate" | "massrate" => {
                let v = args.f64_where(kw, "positive", |v| v > 0.0)?;
                let r = if kw == "particlerate" {
                    Rate::Particles(v)
                } else {
                    Rate::Mass(v)
                };
                let other = |(prev, _): &(Rate, Span)| {
                    std::mem::discriminant(prev) != std::mem::discriminant(&r)
                };
                if self.rate.as_ref().is_some_and(other) && self.twice.is_none() {
                    self.twice = Some((args.last().span.clone(), "particlerate and massrate"));
                }
                self.rate = Some((r, args.last().span.clone()));
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The error for both of a pair given, if they were.
    pub fn check_pairs(&self) -> Result<()> {
        match &self.twice {
            Some((span, which)) => Err(InputError::at(
                span.clone(),
                format!("give only one of {which}"),
            )),
            None => Ok(()),
        }
    }
}
