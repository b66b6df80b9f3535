"""strainwave.memory: keeping freed memory changes no figure and ends the per-evaluation page faults."""

import resource
import sys

import pytest

from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate
from strainwave.memory import retain_freed_memory


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_retained_memory_ends_page_faults_and_changes_no_figure():
    design = paper_example()
    before = evaluate(design, sensitivity=False).figures
    assert retain_freed_memory() is True
    assert retain_freed_memory() is True            # once per process; later calls do nothing
    evaluate(design, sensitivity=False)
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    after = evaluate(design, sensitivity=False).figures
    # The default allocator faults ~2400 pages (the temporaries) in again on every evaluation.
    assert resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults < 200
    assert after == before
