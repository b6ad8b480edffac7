"""What a protector is judged on, for many arrangements at once: the batched kernel's outputs
(analysis.engines.batch: wall peak over every step, impulse, arrival time) and the energy left
in the soft beads at the end of the run, measured on its end state by observables.soft_energy
(the section energies' definition: kinetic energy plus the elastic energy in excess of the
static state of the inner contacts and half of the boundary contacts)."""

from dataclasses import dataclass

import numpy as np

from analysis.engines import batch
from analysis.measure import observables
from analysis.model.chain import ChainModel


@dataclass(frozen=True, eq=False)
class Outcomes:
    """One entry per chain, in the order given; analysis.engines.batch defines each measure."""

    wall_peak_N: np.ndarray
    wall_peak_time_s: np.ndarray
    impulse_N_s: np.ndarray
    arrival_time_s: np.ndarray
    soft_energy_J: np.ndarray     # held by the soft material's sections at end_time_s
    arrival_level_N: float
    soft_material: str
    end_time_s: float
    run: batch.BatchRun


def outcomes(models: list[ChainModel], stop_time_s: float | None = None,
             arrival_level_N: float = batch.ARRIVAL_LEVEL_N, soft_material: str = "ptfe",
             threads: int | None = None) -> Outcomes:
    """Integrate the chains together (batch.simulate, same arguments) and measure them."""
    models = list(models)
    run = batch.simulate(models, stop_time_s=stop_time_s, arrival_level_N=arrival_level_N,
                         threads=threads)
    soft = np.array([observables.soft_energy(model, end, soft_material)[-1]
                     for model, end in zip(models, run.end, strict=True)])
    return Outcomes(wall_peak_N=run.wall_peak_N, wall_peak_time_s=run.wall_peak_time_s,
                    impulse_N_s=run.impulse_N_s, arrival_time_s=run.arrival_time_s,
                    soft_energy_J=soft, arrival_level_N=arrival_level_N,
                    soft_material=soft_material, end_time_s=run.end_time_s, run=run)
