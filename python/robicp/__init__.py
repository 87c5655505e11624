"""robicp: robust ICP point cloud registration.

The 14 outlier filters of Babin, Giguere and Pomerleau (ICRA 2019) and libpointmatcher's ICP modules, configured
by libpointmatcher's YAML, with the speed of the C++ core (this package calls the same library as the `robicp`
command). Clouds and transforms are numpy arrays.

    import robicp
    ref = robicp.read_cloud("outdoor-cloud.00000.vtk")
    read = robicp.read_cloud("outdoor-cloud.00001.vtk")
    result = robicp.Pipeline.paper("Var. Trim.").register(ref, read)
    print(result.transform, result.status)

robicp.study.load(db) reads a study's results database.
"""
from ._robicp import (Cloud, ConfigError, Error, FileError, Pipeline, Reference, Result, __version__,
                      default_config, paper_filters, paper_parameter, random_perturbation, read_cloud,
                      transform_errors, write_cloud)
from . import study

__all__ = ["Cloud", "ConfigError", "Error", "FileError", "Pipeline", "Reference", "Result", "default_config", "paper_filters",
           "paper_parameter", "random_perturbation", "read_cloud", "transform_errors", "write_cloud", "study"]
