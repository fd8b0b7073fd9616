"""D2Q9 lattice-Boltzmann solver (TRT, Bouzidi walls, momentum-exchange forces), numba-fused with a numpy
reference. Split like lettuce/XLB: lattice, equilibrium, collision, boundary, flows, simulation, and a step's
implementations: numpy_step (the numpy reference, one array operation at a time), kernels (numba, fused, with one
node's collision in kernel_collision) and cuda. No Gymnasium imports."""

from .boundary import Disk, HalfDisk, Links, XEdges, YEdges, build_links
from .collision import TRT
from .flows import Flow
from .lattice import tau_from_viscosity, viscosity_from_tau
from .simulation import Simulation, SimulationState

__all__ = [
    "TRT",
    "Disk",
    "Flow",
    "HalfDisk",
    "Links",
    "Simulation",
    "SimulationState",
    "XEdges",
    "YEdges",
    "build_links",
    "tau_from_viscosity",
    "viscosity_from_tau",
]
