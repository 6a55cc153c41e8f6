"""``python -m simulation run`` and ``campaign``: formats, progress bar, one-line errors."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from simulation.__main__ import main

SUMMARY_KEYS = {
    "aircraft", "wind_ms", "flights", "landed_pct", "off_rails_pct", "failure_pct",
    "mean_x_m", "std_x_m", "mean_y_m", "std_y_m", "mean_speed_ms", "std_speed_ms",
}


def test_run_json_and_csv(capsys, tmp_path):
    csv = tmp_path / "cycle.csv"
    code = main(["run", "--aircraft", "light", "--disturbance", "none", "--format", "json",
                 "--csv", str(csv)])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["outcome"] == "landed"
    for key in ("touchdown_x_m", "touchdown_y_m", "landing_speed_ms", "sink_rate_ms",
                "slide_stop_x_m", "peak_tension_N", "go_arounds", "flight_time_s"):
        assert key in out
    assert out["invariants"]["passed"] is True
    df = pd.read_csv(csv)
    assert {"t_s", "pX_m", "tension_N", "tether_paid_out_m", "phase"} <= set(df.columns)
    assert {"pattern", "final", "touchdown"} <= set(df["phase"])


def test_campaign_json_with_progress(capsys, tmp_path):
    out_file = tmp_path / "c.json"
    code = main(["campaign", "--aircraft", "light", "--wind", "0,2", "--flights", "2",
                 "--seed", "5", "--workers", "2", "--format", "json", "--progress", "always",
                 "-o", str(out_file)])
    assert code == 0
    err = capsys.readouterr().err
    assert "4/4" in err and "flight/s" in err  # tqdm's count and rate
    doc = json.loads(out_file.read_text())
    assert len(doc["summary"]) == 2 and SUMMARY_KEYS <= set(doc["summary"][0])
    assert len(doc["flights"]) == 4 and {"seed", "outcome"} <= set(doc["flights"][0])


def test_campaign_with_dryden_turbulence(capsys):
    assert main(["campaign", "--aircraft", "light", "--wind", "2", "--flights", "1",
                 "--workers", "1", "--disturbance", "dryden", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["disturbance"] == "dryden"
    assert doc["flights"][0]["disturbance"] == "dryden"
    assert doc["summary"][0]["flights"] == 1
    # the same flight in still air: the turbulence was flown, not only named
    assert main(["campaign", "--aircraft", "light", "--wind", "2", "--flights", "1",
                 "--workers", "1", "--disturbance", "none", "--format", "json"]) == 0
    calm = json.loads(capsys.readouterr().out)
    assert calm["flights"][0]["seed"] == doc["flights"][0]["seed"]
    assert calm["flights"][0]["touchdown_y_m"] != doc["flights"][0]["touchdown_y_m"]


def test_gust_period_changes_the_wind_flown(capsys):
    def y(period):
        assert main(["campaign", "--aircraft", "light", "--wind", "2", "--flights", "1",
                     "--workers", "1", "--gust-period", period, "--format", "json"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert doc["gust_period_s"] == float(period)
        assert doc["flights"][0]["gust_period_s"] == float(period)
        return doc["flights"][0]["touchdown_y_m"]

    assert y("0.5") != y("2")


def test_campaign_csv_and_text(capsys):
    assert main(["campaign", "--aircraft", "heavy", "--wind", "0", "--flights", "1",
                 "--workers", "1", "--format", "csv"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith(
        "index,aircraft,wind_ms,seed,controller,disturbance,gust_period_s,gust_amplitude,w20_ms,"
        "outcome")
    assert main(["campaign", "--aircraft", "light", "--wind", "0", "--flights", "1",
                 "--workers", "1"]) == 0
    assert "landed_pct" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, arg",
    [
        (["run", "--wind", "-1"], "--wind"),
        (["run", "--controller", "pid"], "--controller"),
        (["run", "--seed", "x"], "--seed"),
        (["run", "--disturbance", "storm"], "--disturbance"),
        (["campaign", "--aircraft", "light,medium"], "--aircraft"),
        (["campaign", "--wind", "0,30"], "--wind"),
        (["campaign", "--flights", "0"], "--flights"),
        (["campaign", "--workers", "-2"], "--workers"),
        (["campaign", "--format", "xml"], "--format"),
        (["campaign", "--disturbance", "storm"], "--disturbance"),
        (["campaign", "--gust-period", "0"], "--gust-period"),
        (["run", "--gust-period", "x"], "--gust-period"),
    ],
)
def test_bad_arguments_one_line_exit_2(capsys, argv, arg):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and arg in err


def test_campaign_is_quiet_off_a_terminal_and_refuses_empty_list_items(capsys):
    assert main(["campaign", "--aircraft", "light", "--wind", "2", "--flights", "1",
                 "--workers", "1", "--format", "json"]) == 0
    assert capsys.readouterr().err == ""  # stderr is not a terminal here: no bar
    for args in (["--wind", "0,,6"], ["--aircraft", "light,"]):
        assert main(["campaign", *args, "--flights", "1"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "an empty item" in err[0]


def test_campaign_over_intensities_prints_the_envelope(capsys):
    assert main(["campaign", "--aircraft", "light", "--wind", "0", "--flights", "1",
                 "--workers", "1", "--controller", "scheduled+go-around", "--disturbance",
                 "dryden", "--turbulence", "2,moderate", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r["w20_ms"] for r in doc["envelope"]] == pytest.approx([2.0, 30 * 0.514444])
    assert doc["turbulence"] == ["Dryden, W20 2.0 m/s", "Dryden, moderate (W20 15.4 m/s)"]
    assert set(doc["envelope_edge_w20_ms"]) == {"light"} and doc["envelope_threshold"] == 0.98
    assert [f["w20_ms"] for f in doc["flights"]] == pytest.approx([2.0, 30 * 0.514444])
    assert main(["campaign", "--aircraft", "light", "--wind", "0", "--flights", "1",
                 "--workers", "1", "--disturbance", "dryden", "--turbulence", "2,4"]) == 0
    assert "landing envelope" in capsys.readouterr().out


@pytest.mark.parametrize("argv, word", [
    (["--turbulence", "gale", "--disturbance", "dryden"], "--turbulence"),
    (["--turbulence", "2,4"], "--turbulence"),  # several intensities need Dryden
    (["--gust-amplitude", "1.5"], "--gust-amplitude"),
    (["--turbulence", "0,,4", "--disturbance", "dryden"], "--turbulence"),
])
def test_bad_turbulence_is_one_line_and_exit_2(capsys, argv, word):
    assert main(["campaign", "--aircraft", "light", "--flights", "1", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and word in err


def test_launch_gust_limit_option(capsys):
    base = ["run", "--aircraft", "light", "--controller", "scheduled+go-around",
            "--disturbance", "dryden", "--turbulence", "moderate", "--format", "json"]
    assert main(base) == 0
    refused = json.loads(capsys.readouterr().out)
    assert refused["outcome"] == "aborted" and refused["launch_gust_limit_ms"] == 1.8
    assert main([*base, "--launch-gust-limit", "0"]) == 0
    flown = json.loads(capsys.readouterr().out)
    assert flown["launch_gust_limit_ms"] == 0.0 and flown["outcome"] != "aborted"
    assert main(["run", "--launch-gust-limit", "20"]) == 2
    assert "--launch-gust-limit" in capsys.readouterr().err
