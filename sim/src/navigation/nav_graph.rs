//! The reachable grid as a graph, and shortest action sequences over (cell, heading).

use std::collections::{HashMap, VecDeque};

use glam::{IVec2, Vec2};

use super::reachable::{check_move, check_stand};
use crate::action::Action;
use crate::physics::PhysicsWorld;
use crate::scene::Scene;
use crate::types::AgentPose;

/// Most grid cells one graph holds.
pub const MAX_GRID_CELLS: usize = 250_000;

/// Grid steps for the four headings, in rotation order: 0° (+z), 90° (+x), 180° (-z), 270° (-x).
const HEADINGS: [IVec2; 4] = [
    IVec2::new(0, 1),
    IVec2::new(1, 0),
    IVec2::new(0, -1),
    IVec2::new(-1, 0),
];

/// Every grid position reachable from a start, and which neighbours each can step to.
#[derive(Clone, Debug)]
pub struct NavGraph {
    origin: Vec2,
    step_m: f32,
    cells: Vec<IVec2>,
    index: HashMap<IVec2, usize>,
    /// For each cell, the neighbour one step along each heading, if that move is free.
    edges: Vec<[Option<usize>; 4]>,
}

impl NavGraph {
    /// Explores the grid of spacing `step_m` anchored at `start`, moving the agent's body
    /// (all or nothing) between neighbouring cells. Empty when the agent cannot stand at `start`.
    pub fn build(
        physics: &PhysicsWorld,
        scene: &Scene,
        start: Vec2,
        step_m: f32,
        ignore: Option<usize>,
    ) -> NavGraph {
        let mut g = NavGraph {
            origin: start,
            step_m,
            cells: Vec::new(),
            index: HashMap::new(),
            edges: Vec::new(),
        };
        if check_stand(physics, scene, start, ignore).is_err() {
            return g;
        }
        g.add(IVec2::ZERO);
        let mut queue = VecDeque::from([0usize]);
        while let Some(ci) = queue.pop_front() {
            let c = g.cells[ci];
            for (h, d) in HEADINGS.iter().enumerate() {
                let n = c + *d;
                if let Some(&ni) = g.index.get(&n) {
                    // Moves are symmetric: reuse the answer found from the other side.
                    if g.edges[ni][(h + 2) % 4] == Some(ci) {
                        g.edges[ci][h] = Some(ni);
                        continue;
                    }
                }
                if check_move(physics, scene, g.at(c), g.at(n), ignore).is_err() {
                    continue;
                }
                let ni = match g.index.get(&n) {
                    Some(&ni) => ni,
                    None if g.cells.len() < MAX_GRID_CELLS => {
                        queue.push_back(g.cells.len());
                        g.add(n)
                    }
                    None => continue,
                };
                g.edges[ci][h] = Some(ni);
            }
        }
        g
    }

    fn add(&mut self, c: IVec2) -> usize {
        let i = self.cells.len();
        self.cells.push(c);
        self.index.insert(c, i);
        self.edges.push([None; 4]);
        i
    }

    fn at(&self, c: IVec2) -> Vec2 {
        self.origin + c.as_vec2() * self.step_m
    }

    /// Number of reachable cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether no cell is reachable.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Position (x, z) of cell `i`.
    pub fn position(&self, i: usize) -> Vec2 {
        self.at(self.cells[i])
    }

    /// All reachable positions sorted by (x, z), as AI2-THOR's GetReachablePositions lists them.
    pub fn positions(&self) -> Vec<Vec2> {
        let mut cells = self.cells.clone();
        cells.sort_by_key(|c| (c.x, c.y));
        cells.into_iter().map(|c| self.at(c)).collect()
    }

    /// The cell at `p`, if `p` lies on a reachable grid point (within 1 cm).
    pub fn cell_at(&self, p: Vec2) -> Option<usize> {
        let rel = (p - self.origin) / self.step_m;
        let c = rel.round().as_ivec2();
        ((self.at(c) - p).length() < 0.01)
            .then(|| self.index.get(&c).copied())
            .flatten()
    }

    /// The shortest sequence of MoveAhead / RotateLeft / RotateRight from `from` to a pose that
    /// satisfies `goal(cell, heading)`, heading being 0..4 for 0°, 90°, 180°, 270°. `None` when
    /// `from` is off the grid or not a multiple of 90°, or no goal pose is reachable.
    pub fn plan(
        &self,
        from: AgentPose,
        goal: impl Fn(usize, usize) -> bool,
    ) -> Option<Vec<Action>> {
        let tree = self.search(from)?;
        let best = (0..self.cells.len() * 4)
            .filter(|&s| tree.cost[s] != u32::MAX && goal(s / 4, s % 4))
            .min_by_key(|&s| (tree.cost[s], s))?;
        tree.path_to(best / 4, best % 4)
    }

    /// Breadth-first search over (cell, heading) from `from`: the cost of reaching every pose and
    /// the way there. `None` when `from` is off the grid or its heading is not a multiple of 90°.
    pub fn search(&self, from: AgentPose) -> Option<PathTree> {
        let start_cell = self.cell_at(from.position)?;
        let h = from.rotation_deg / 90.0;
        if (h - h.round()).abs() > 1e-3 {
            return None;
        }
        let start_heading = (h.round() as i64).rem_euclid(4) as usize;
        let n = self.cells.len() * 4;
        let mut tree = PathTree {
            cost: vec![u32::MAX; n],
            came: vec![None; n],
        };
        let s0 = start_cell * 4 + start_heading;
        tree.cost[s0] = 0;
        let mut queue = VecDeque::from([s0]);
        while let Some(s) = queue.pop_front() {
            let (cell, heading) = (s / 4, s % 4);
            // Order matters for ties: forward first, then left, then right.
            let next = [
                (
                    self.edges[cell][heading].map(|n| n * 4 + heading),
                    Step::Ahead,
                ),
                (Some(cell * 4 + (heading + 3) % 4), Step::Left),
                (Some(cell * 4 + (heading + 1) % 4), Step::Right),
            ];
            for (n, step) in next {
                if let Some(n) = n.filter(|&n| tree.cost[n] == u32::MAX) {
                    tree.cost[n] = tree.cost[s] + 1;
                    tree.came[n] = Some((s as u32, step));
                    queue.push_back(n);
                }
            }
        }
        Some(tree)
    }
}

#[derive(Clone, Copy, Debug)]
enum Step {
    Ahead,
    Left,
    Right,
}

/// Shortest ways from one pose to every (cell, heading) of a [`NavGraph`].
#[derive(Clone, Debug)]
pub struct PathTree {
    cost: Vec<u32>,
    came: Vec<Option<(u32, Step)>>,
}

impl PathTree {
    /// Actions needed to reach (cell, heading); `None` when unreachable.
    pub fn cost(&self, cell: usize, heading: usize) -> Option<u32> {
        self.cost
            .get(cell * 4 + heading)
            .copied()
            .filter(|&c| c != u32::MAX)
    }

    /// The actions to (cell, heading); `None` when unreachable.
    pub fn path_to(&self, cell: usize, heading: usize) -> Option<Vec<Action>> {
        self.cost(cell, heading)?;
        let mut actions = Vec::new();
        let mut cur = cell * 4 + heading;
        while let Some((prev, step)) = self.came[cur] {
            actions.push(match step {
                Step::Ahead => Action::MoveAhead,
                Step::Left => Action::RotateLeft,
                Step::Right => Action::RotateRight,
            });
            cur = prev as usize;
        }
        actions.reverse();
        Some(actions)
    }
}
