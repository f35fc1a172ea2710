//! The view of the world: the renderer and its meshes, the current frame and the visibility it
//! implies. It reads the world (through a metadata snapshot) and never writes it.

use super::world::World;
use crate::error::SimError;
use crate::render::{Camera, Frame, MeshLibrary, RenderConfig, Renderer, extract};
use crate::scene::Scene;
use hearth_api::Metadata;

/// What the agent sees from one pose: the frame and, per entity, AI2-THOR's visibility (enough
/// pixels and within reach).
#[derive(Clone, Debug)]
pub struct Sight {
    pub frame: Frame,
    pub visible: Vec<bool>,
}

/// The renderer and the current frame.
pub(super) struct View {
    renderer: Option<Renderer>,
    meshes: MeshLibrary,
    /// What the agent saw when the world was last drawn.
    current: Option<Sight>,
    /// Whether the world changed since `current` was drawn (on-demand rendering).
    stale: bool,
    triangles: usize,
    render_error: Option<String>,
}

impl View {
    /// A view of `scene`; no renderer when rendering is off.
    pub(super) fn new(config: &RenderConfig, scene: &Scene) -> Result<View, SimError> {
        Ok(View {
            renderer: if config.enabled {
                Some(Renderer::new(config)?)
            } else {
                None
            },
            meshes: MeshLibrary::new(scene),
            current: None,
            stale: true,
            triangles: 0,
            render_error: None,
        })
    }

    /// A new scene: its meshes replace the old scene's.
    pub(super) fn set_scene(&mut self, scene: &Scene) {
        self.meshes = MeshLibrary::new(scene);
    }

    /// The world changed: the current frame no longer shows it.
    pub(super) fn mark_stale(&mut self) {
        self.stale = true;
    }

    /// What the agent sees now, drawn first if the world changed since the last frame; `None`
    /// when rendering is off or failed.
    pub(super) fn sight(&mut self, world: &World) -> Option<&Sight> {
        if self.stale && self.renderer.is_some() {
            let mut metadata = world.metadata();
            self.draw_current(world, &mut metadata);
        }
        self.current.as_ref()
    }

    /// The last frame drawn, without drawing (it may be stale under on-demand rendering).
    pub(super) fn last(&self) -> Option<&Sight> {
        self.current.as_ref()
    }

    /// Draws the agent's view of the world `metadata` describes and fills in its visibility.
    pub(super) fn draw_current(&mut self, world: &World, metadata: &mut Metadata) {
        let recycled: Vec<Frame> = self.current.take().map(|s| s.frame).into_iter().collect();
        if let Some(sight) = self.look(world, metadata, recycled) {
            for (o, &v) in metadata.objects.iter_mut().zip(&sight.visible) {
                o.visible = Some(v);
            }
            self.current = Some(sight);
            self.stale = false;
        }
    }

    /// What the agent would see from where the world has it stand: a fresh frame, leaving the
    /// current one as it is (for probes).
    pub(super) fn sight_of(&mut self, world: &World) -> Option<Sight> {
        self.look(world, &world.metadata(), Vec::new())
    }

    fn look(&mut self, world: &World, metadata: &Metadata, recycled: Vec<Frame>) -> Option<Sight> {
        let frame = self
            .render(world, metadata, &[world.camera()], recycled)?
            .pop()?;
        let counts = frame.entity_pixel_counts(world.entities.len());
        let min_pixels = world.config.render.min_visible_pixels;
        let reach = world.config.agent.visibility_distance_m;
        let visible = metadata
            .objects
            .iter()
            .zip(&counts)
            .map(|(o, &n)| n >= min_pixels && o.distance_m <= reach)
            .collect();
        Some(Sight { frame, visible })
    }

    /// Renders the world `metadata` describes from `cameras`; `None` when rendering is off or
    /// failed (the failure is kept for [`View::render_error`]).
    pub(super) fn render(
        &mut self,
        world: &World,
        metadata: &Metadata,
        cameras: &[Camera],
        recycled: Vec<Frame>,
    ) -> Option<Vec<Frame>> {
        let renderer = self.renderer.as_mut()?;
        let frame_scene = extract(&world.scene, &world.entities, &self.meshes, metadata);
        self.triangles = frame_scene.triangles(&self.meshes);
        match renderer.render(&frame_scene, &self.meshes, cameras, recycled) {
            Ok(frames) => Some(frames),
            Err(e) => {
                self.render_error = Some(e.to_string());
                None
            }
        }
    }

    pub(super) fn triangles(&self) -> usize {
        self.triangles
    }

    pub(super) fn render_error(&self) -> Option<&str> {
        self.render_error.as_deref()
    }

    pub(super) fn renderer_name(&self) -> Option<String> {
        self.renderer.as_ref().map(Renderer::describe)
    }
}
