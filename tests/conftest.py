"""Fixtures of both tiers: scenes written as real YAML files and read by the real loader, the
tiny design search run by the pipeline's steps, and the session's pipeline run started in the
background."""

import itertools
import json

import pytest

from analysis.model import chain
from analysis.pipeline import steps
from analysis.setup import scenes
from analysis.studies.design import space as design
from tests.helpers import scene_data, write_scene, write_study


@pytest.fixture
def make_scene(tmp_path):
    """make_scene(**top_level_keys) -> Scene, written to a YAML file and loaded."""
    counter = itertools.count()

    def make(**changes):
        data = scene_data(**changes)
        data["name"] = f"scene_{next(counter)}"
        return scenes.load(write_scene(tmp_path, data))

    return make


@pytest.fixture
def make_model(make_scene):
    return lambda **changes: chain.build(make_scene(**changes))


@pytest.fixture(scope="session")
def tiny_design(tmp_path_factory):
    """The tiny study (tests.helpers.TINY_DESIGN): its jobs, merged and written by the
pipeline's steps (no Snakemake), as (config, search, out folder, the jobs' parts)."""
    folder = tmp_path_factory.mktemp("design")
    path = write_study(folder)
    config = design.load_config(path)
    parts = []
    for loading, jobs in design.jobs(config).items():
        for job in jobs:
            parts.append(folder / "parts" / f"{loading}_{job}.json")
            steps.design_job(path, loading, job, parts[-1])
    search = steps.design_rank(path, parts, folder / "out")
    return config, search, folder / "out", [json.loads(p.read_text()) for p in parts]


def _reads_the_pipeline_run(item) -> bool:
    return "pipeline_run" in getattr(item, "fixturenames", ())


def pytest_collection_modifyitems(items):
    """The tests that read the pipeline run go last (in their order): every other test runs
    while that run's jobs do, instead of after it, when the cores would otherwise wait for
    its last, single jobs (the report)."""
    items[:] = ([i for i in items if not _reads_the_pipeline_run(i)]
                + [i for i in items if _reads_the_pipeline_run(i)])


@pytest.fixture(scope="session", autouse=True)
def pipeline_in_background(request, tmp_path_factory):
    """When the session holds a test that reads the pipeline run (fixture pipeline_run), that
    run's process, started at the session's first test (tests/integration/pipeline_run.py
    says why) and ended with the session if it is still going; None otherwise."""
    if not any(_reads_the_pipeline_run(item) for item in request.session.items):
        yield None
        return
    from tests.integration.pipeline_run import Background
    run = Background(tmp_path_factory.mktemp("pipeline"))
    yield run
    run.stop()
