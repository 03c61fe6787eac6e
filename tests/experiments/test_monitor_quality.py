from skillgrade.experiments.monitor_quality import markdown, monitor_quality, score_run


def detected(kind, iteration, a, b):
    return {"kind": kind, "iteration": iteration, "x_range_m": [a, b]}


def truth(kind, iteration, a, b):
    return {"kind": kind, "iteration": iteration, "x_min_m": a, "x_max_m": b}


def test_matching_needs_kind_iteration_and_overlap():
    real = [truth("collapse", 2, 0.40, 0.45), truth("collapse", 3, 0.20, 0.22)]
    found = [detected("collapse", 2, 0.46, 0.50),   # overlaps within the tolerance
             detected("collapse", 3, 0.60, 0.62),   # wrong place
             detected("accumulation_shift", 2, 0.40, 0.45)]
    score = score_run(found, real, "collapse", tolerance_m=0.02)
    assert (score.true_positives, score.false_positives, score.false_negatives) == (1, 1, 1)
    assert score.precision == 0.5 and score.recall == 0.5


def test_totals_over_runs_and_empty_cases():
    runs = [{"detected_events": [], "ground_truth_events": []}]
    scores = monitor_quality(runs)
    assert all(s.precision is None and s.recall is None for s in scores)
    assert "| collapse | 0 | 0 | 0 | - | - |" in markdown(scores)


def test_ground_truth_outside_the_desired_profile_is_not_scored():
    run = {"desired_span_m": [0.2, 0.6],
           "detected_events": [],
           "ground_truth_events": [truth("accumulation_shift", 1, 0.70, 0.85),  # where the pile was dropped
                                   truth("accumulation_shift", 1, 0.55, 0.65)]}  # overlaps the profile
    (_, shift) = monitor_quality([run])
    assert shift.false_negatives == 1


def test_one_collapse_recorded_under_two_causes_is_one_real_event():
    real = [dict(truth("collapse", 1, 0.40, 0.45), cause="intact_failure"),
            dict(truth("collapse", 1, 0.43, 0.50), cause="graded_inflow"),
            dict(truth("collapse", 1, 0.60, 0.62), cause="graded_inflow"),  # elsewhere: another event
            dict(truth("collapse", 2, 0.44, 0.46), cause="graded_inflow")]  # another pass: another event
    score = score_run([detected("collapse", 1, 0.41, 0.42)], real, "collapse", tolerance_m=0.0)
    assert (score.true_positives, score.false_positives, score.false_negatives) == (1, 0, 2)
