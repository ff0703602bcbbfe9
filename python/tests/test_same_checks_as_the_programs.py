"""Python runs get the same range checks as the programs' options (the studies
check their configuration before any work, whoever filled it in), and
arguments of a confusing type are refused instead of silently reinterpreted."""

import os

import pytest

import kneesim

ARGS = dict(tests=["ap"], steps=1)


@pytest.mark.parametrize("angles", [[1e6], [-400.0], [float("nan")]])
def test_laxity_angles_outside_zero_to_120_deg_are_refused(angles):
    with pytest.raises(kneesim.InputError, match="angles"):
        kneesim.run_laxity(angles=angles, **ARGS)


def test_a_string_of_angles_is_refused_not_read_digit_by_digit():
    with pytest.raises(kneesim.InputError, match="angles"):
        kneesim.run_laxity(angles="30", **ARGS)


def test_one_angle_as_a_number_runs_that_angle():
    r = kneesim.run_laxity(angles=30, **ARGS)
    assert r.info["runs"] == 1 and r.info["failed_runs"] == 0


def test_laxity_steps_beyond_the_programs_range_are_refused():
    with pytest.raises(kneesim.InputError, match="load steps"):
        kneesim.run_laxity(angles=[30], tests=["ap"], steps=1000)


@pytest.mark.parametrize("options", [dict(window=1e9), dict(window=0.0), dict(duration=1e4),
                                     dict(accuracy=1.0), dict(max_flexion=500.0), dict(frequency=100.0)])
def test_knee_flexion_values_outside_kneesim_cmcs_ranges_are_refused(options):
    with pytest.raises(kneesim.InputError, match="knee-flexion study|duration"):
        kneesim.run_knee_flexion(**options)


@pytest.mark.parametrize("options,field", [(dict(duration=100.0), "duration"),
                                           (dict(cycle_fraction=0.001), "cycle fraction")])
def test_gait_values_outside_kneesim_gaits_ranges_are_refused(options, field):
    with pytest.raises(kneesim.InputError, match=field):
        kneesim.run_gait(knee="kinematic", **options)


def test_a_bytes_output_folder_is_the_path_it_spells(tmp_path):
    out = os.fsencode(str(tmp_path / "bytes_out"))
    kneesim.run_laxity(angles=[30], out=out, **ARGS)
    assert (tmp_path / "bytes_out" / "summary.json").is_file()
    assert not any("b'" in p.name for p in tmp_path.iterdir())
