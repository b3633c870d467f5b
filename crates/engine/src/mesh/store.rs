//! The meshes of a simulation: the world owns them, as it owns the particles.
//!
//! `fix mesh/surface` reads a mesh and puts it here under its fix ID ([`Meshes::insert`]);
//! `fix wall/gran ... mesh` reads the meshes it names each step, and a moving mesh
//! (`fix move/mesh`) will move their nodes in place, bumping [`MeshWall::generation`] so
//! that the walls know their triangle grids are stale. `unfix` of the mesh fix takes the
//! mesh out again ([`Meshes::remove`]).

use super::{Mesh, V3};

/// A mesh with what the walls need to know of it besides its triangles.
#[derive(Clone, Debug)]
pub struct MeshWall {
    /// ID of the `fix mesh/surface` that made it.
    pub fix_id: String,
    /// The triangles.
    pub mesh: Mesh,
    /// The wall's material: an atom type, 1-based as in the script (`type T`).
    pub atom_type: usize,
    /// `temperature T`: the wall's constant temperature for heat conduction, if given.
    pub temperature: Option<f64>,
    /// The velocity of each node of each triangle when the mesh moves; None at rest (the
    /// wall velocity at a contact is the nodes' velocities weighted by the barycentric
    /// coordinates of the contact point, as in LIGGGHTS).
    pub node_velocity: Option<Vec<[V3; 3]>>,
    /// Counts the changes of the nodes (0 for a mesh as read).
    pub generation: u64,
}

impl MeshWall {
    /// A mesh at rest.
    pub fn new(fix_id: &str, mesh: Mesh, atom_type: usize, temperature: Option<f64>) -> Self {
        MeshWall {
            fix_id: fix_id.to_string(),
            mesh,
            atom_type,
            temperature,
            node_velocity: None,
            generation: 0,
        }
    }

    /// The wall velocity at the point with barycentric coordinates `bary` of triangle
    /// `tri` (zero at rest): `Σ_k bary_k v_k`, summed in LIGGGHTS's order.
    pub fn velocity_at(&self, tri: usize, bary: &V3) -> V3 {
        match &self.node_velocity {
            None => [0.0; 3],
            Some(v) => {
                let v = &v[tri];
                std::array::from_fn(|d| bary[0] * v[0][d] + bary[1] * v[1][d] + bary[2] * v[2][d])
            }
        }
    }
}

/// All meshes, in the order their fixes were defined.
#[derive(Clone, Debug, Default)]
pub struct Meshes {
    walls: Vec<MeshWall>,
}

impl Meshes {
    /// The mesh of fix `id`.
    pub fn get(&self, id: &str) -> Option<&MeshWall> {
        self.walls.iter().find(|m| m.fix_id == id)
    }

    /// The mesh of fix `id`, to change.
    pub fn get_mut(&mut self, id: &str) -> Option<&mut MeshWall> {
        self.walls.iter_mut().find(|m| m.fix_id == id)
    }

    /// Add a mesh (one of the same fix ID is replaced in place).
    pub fn insert(&mut self, wall: MeshWall) {
        match self.walls.iter_mut().find(|m| m.fix_id == wall.fix_id) {
            Some(old) => *old = wall,
            None => self.walls.push(wall),
        }
    }

    /// Take out the mesh of fix `id` (nothing if there is none).
    pub fn remove(&mut self, id: &str) {
        self.walls.retain(|m| m.fix_id != id);
    }

    /// The meshes, in definition order.
    pub fn iter(&self) -> impl Iterator<Item = &MeshWall> {
        self.walls.iter()
    }

    /// The number of meshes.
    pub fn len(&self) -> usize {
        self.walls.len()
    }

    /// Whether there is no mesh.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }
}
