//! Named groups of particles, stored as one bit per group in `Particles::mask`.
//!
//! As in LAMMPS, `all` is group 0 and exists from the start; at most 32
//! groups exist at once.

use crate::error::{InputError, Result, Span};

/// The bit of group `all`: set in every particle's mask.
pub const ALL_BIT: u32 = 1;

/// The maximum number of groups (bits in the mask).
pub const MAX_GROUPS: usize = 32;

/// Group names by bit.
#[derive(Clone, Debug)]
pub struct Groups {
    names: Vec<Option<String>>,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; MAX_GROUPS];
        names[0] = Some("all".to_string());
        Groups { names }
    }
}

impl Groups {
    /// The bit of a group, if it exists.
    pub fn bit(&self, name: &str) -> Option<u32> {
        self.names
            .iter()
            .position(|n| n.as_deref() == Some(name))
            .map(|i| 1u32 << i)
    }

    /// The bit of an existing group, or an error at `span`.
    pub fn require(&self, name: &str, span: &Span) -> Result<u32> {
        self.bit(name).ok_or_else(|| {
            InputError::at(
                span.clone(),
                format!(
                    "unknown group '{name}': defined groups are {}",
                    self.names().collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// The bit of a group, creating it if needed.
    pub fn find_or_create(&mut self, name: &str, span: &Span) -> Result<u32> {
        if let Some(b) = self.bit(name) {
            return Ok(b);
        }
        match self.names.iter().position(|n| n.is_none()) {
            Some(i) => {
                self.names[i] = Some(name.to_string());
                Ok(1u32 << i)
            }
            None => Err(InputError::at(
                span.clone(),
                format!("too many groups: at most {MAX_GROUPS} can exist (group delete frees one)"),
            )),
        }
    }

    /// Forget a group (its bit must be cleared in the masks by the caller).
    pub fn delete(&mut self, name: &str) {
        for n in &mut self.names {
            if n.as_deref() == Some(name) {
                *n = None;
            }
        }
    }

    /// The name of each group bit (None for a free bit), for restart files.
    pub fn by_bit(&self) -> &[Option<String>] {
        &self.names
    }

    /// Restore the names by bit (from a restart file).
    pub fn set_by_bit(&mut self, names: Vec<Option<String>>) {
        self.names = names;
        self.names.resize(MAX_GROUPS, None);
        self.names[0] = Some("all".to_string());
    }

    /// Names of the existing groups.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().filter_map(|n| n.as_deref())
    }
}
