//! `hearth._hearth`: the simulator in-process for Python. The Python package (`pysrc/hearth`)
//! builds AI2-THOR's `Controller` and gymnasium's environments on these classes; this module
//! moves plain data across (JSON text for metadata, bytes for frames) and releases the GIL while
//! the simulator works.

mod dataset;
mod errors;
mod evaluate;
mod generate;
mod py_agent;
mod scenes;
mod simulator;
mod thor_metadata;

use pyo3::prelude::*;

#[pymodule]
fn _hearth(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<simulator::Simulator>()?;
    m.add_class::<dataset::Dataset>()?;
    m.add_class::<thor_metadata::ThorSnapshot>()?;
    m.add_function(wrap_pyfunction!(simulator::step_batch, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(generate::generate, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::bundled_scene_names, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::bundled_scenes_dir, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
