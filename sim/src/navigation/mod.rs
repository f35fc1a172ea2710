//! Navigation: the agent's body and camera constants, all-or-nothing moves, the reachable grid and paths on it.

mod agent_config;
mod nav_graph;
mod random_pose;
mod reachable;

pub use agent_config::AgentConfig;
pub use nav_graph::{MAX_GRID_CELLS, NavGraph, PathTree};
pub use random_pose::random_pose;
pub use reachable::{Blocked, check_move, check_stand};
