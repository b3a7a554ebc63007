//! Bad configs cross the boundary as a JS `Error` whose message names the
//! field; nothing panics. Natively the same table checks the crate error the
//! boundary turns into that message.

use serde_json::{json, Value};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// (config, the field the refusal must name)
fn bad_configs() -> Vec<(Value, &'static str)> {
    vec![
        (json!({"preset": "marr", "bins": 0}), "bins"),
        (json!({"preset": "marr", "samples": 0}), "samples"),
        (json!({"preset": "marr", "range": [2.0, 1.0]}), "range"),
        (json!({"preset": "marr", "fft": {"window": "hamming"}}), "window"),
        (json!({"preset": "marr", "fft": {"series": "nope"}}), "series"),
        (json!({"preset": "marr", "bins": "ten"}), "bins"),
        (json!({"preset": "marr", "points": 2}), "points"),
        (json!({"preset": "marr", "order": -1}), "order"),
        (json!({"preset": "no_such_case"}), "preset"),
        (
            json!({"uncertain": [{"id": "no_such_param", "delta": 0.5}]}),
            "uncertain",
        ),
        (json!({"uncertain": []}), "uncertain"),
        (json!({"preset": "marr", "scheme": "sobol"}), "scheme"),
        (json!({"preset": "marr", "output": "nothing"}), "output"),
        (json!({"preset": "marr", "bns": 10}), "bns"),
        (json!({"preset": "marr", "fft": {"t0": 3.0, "t1": 2.0}}), "t"),
        (json!({"preset": "marr", "range": [1.0]}), "range"),
        (json!({"preset": "marr", "seed": -3}), "seed"),
        // the adaptive study's settings, refused before any run (its own plan)
        (
            json!({"preset": "marr", "adaptive": true, "target_error": 1.5}),
            "target_error",
        ),
        (
            json!({"preset": "marr", "adaptive": true, "target_error": 0.0}),
            "target_error",
        ),
        (
            json!({"preset": "marr", "adaptive": true, "max_runs": 5}),
            "max_runs",
        ),
        (
            json!({"preset": "marr", "adaptive": true, "max_runs": 200000}),
            "max_runs",
        ),
    ]
}

/// Natively: the study's own refusals. The plan checks every setting,
/// PDF and FFT ones included, before any run, as the boundary relies on.
#[cfg(not(target_arch = "wasm32"))]
fn refusal(config: &Value) -> Option<String> {
    use wheelrail::study::{adaptive_plan, StudyConfig, StudyPlan};
    StudyConfig::from_json(config.clone())
        .and_then(|c| {
            if c.adaptive {
                adaptive_plan(&c)
            } else {
                StudyPlan::new(c)
            }
        })
        .err()
        .map(|e| e.to_string())
}

#[cfg(target_arch = "wasm32")]
fn refusal(config: &Value) -> Option<String> {
    use wasm_bindgen::JsCast;
    // a plain JS object, as a page would pass
    let js = js_sys::JSON::parse(&config.to_string()).expect("JSON");
    match wheelrail::wasm::Study::new(js) {
        Err(e) => {
            let err: js_sys::Error = e.dyn_into().expect("a JS Error, not a bare value");
            Some(String::from(err.message()))
        }
        Ok(mut s) => {
            let det = s.run_deterministic().ok()?;
            let det = det.to_vec();
            s.add_deterministic(&det).ok()?;
            for i in 0..s.n_points() {
                let p = s.run_point(i).ok()?.to_vec();
                s.add_point(i, &p).ok()?;
            }
            match s.fit() {
                Err(e) => Some(String::from(
                    e.dyn_into::<js_sys::Error>().expect("a JS Error").message(),
                )),
                Ok(_) => None,
            }
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn bad_configs_are_refused_naming_the_field() {
    for (config, field) in bad_configs() {
        let msg = refusal(&config).unwrap_or_else(|| panic!("{config} was accepted"));
        assert!(
            msg.starts_with(field),
            "{config}: the message {msg:?} does not start with the field {field:?}"
        );
        assert!(
            msg.len() > field.len() + 3,
            "{config}: {msg:?} says what is wrong"
        );
    }
}

#[cfg(target_arch = "wasm32")]
mod js_only {
    use wasm_bindgen::{JsCast, JsValue};
    use wasm_bindgen_test::wasm_bindgen_test;
    use wheelrail::wasm::{describe, Study};

    fn message(e: JsValue) -> String {
        String::from(e.dyn_into::<js_sys::Error>().expect("a JS Error").message())
    }

    #[wasm_bindgen_test]
    fn not_an_object_is_refused_as_config() {
        for v in [
            JsValue::NULL,
            JsValue::UNDEFINED,
            JsValue::from(3),
            JsValue::from_str("marr"),
            js_sys::Array::new().into(),
        ] {
            let m = message(Study::new(v).err().expect("refused"));
            assert!(m.starts_with("config:"), "{m}");
        }
    }

    #[wasm_bindgen_test]
    fn nan_from_an_empty_box_names_the_field() {
        let o = js_sys::Object::new();
        js_sys::Reflect::set(&o, &"preset".into(), &"marr".into()).unwrap();
        js_sys::Reflect::set(&o, &"bins".into(), &JsValue::from_f64(f64::NAN)).unwrap();
        let m = message(Study::new(o.into()).err().expect("refused"));
        assert!(m.starts_with("bins"), "{m}");
    }

    #[wasm_bindgen_test]
    fn out_of_range_points_and_garbage_trajectories_are_errors() {
        let cfg = js_sys::JSON::parse(r#"{"preset": "marr"}"#).unwrap();
        let mut s = Study::new(cfg).expect("marr");
        assert_eq!((s.basis_size(), s.n_points()), (5, 15));
        assert!(message(s.run_point(15).err().unwrap()).starts_with("point"));
        assert!(message(s.add_point(99, &[1.0, 2.0]).err().unwrap()).starts_with("point"));
        assert!(message(s.add_point(0, &[]).err().unwrap()).starts_with("point"));
        assert!(message(s.add_point(0, &[1e9, 0.0]).err().unwrap()).starts_with("point"));
        assert!(message(s.add_point(0, &[f64::NAN, 0.0]).err().unwrap()).starts_with("point"));
        assert!(
            message(s.add_deterministic(&[3.0, 0.0, 0.1, 0.2, 7.0]).err().unwrap())
                .starts_with("deterministic")
        );
        assert!(message(s.fit().err().unwrap()).starts_with("deterministic"));
        assert!(message(s.refit("nothing").err().unwrap()).starts_with("output"));
        assert!(message(s.stats_csv().err().unwrap()).starts_with("fit"));
    }

    #[wasm_bindgen_test]
    fn describe_lists_parameters_presets_and_outputs() {
        let d: serde_json::Value = serde_wasm_bindgen::from_value(describe().unwrap()).unwrap();
        assert_eq!(d["presets"].as_array().unwrap().len(), 12);
        assert!(d["params"].as_array().unwrap().len() > 30);
        assert!(d["outputs"]
            .as_array()
            .unwrap()
            .iter()
            .any(|o| o["id"] == "mu_total"));
        assert!(d["uncertain"]
            .as_array()
            .unwrap()
            .iter()
            .any(|o| o["id"] == "sleeper_distance"));
    }

    fn get(o: &JsValue, key: &str) -> JsValue {
        js_sys::Reflect::get(o, &key.into()).expect("property")
    }

    fn marr_fitted() -> Study {
        let mut s = Study::new(js_sys::JSON::parse(r#"{"preset": "marr"}"#).unwrap()).expect("marr");
        let det = s.run_deterministic().unwrap().to_vec();
        s.add_deterministic(&det).unwrap();
        for i in 0..s.n_points() {
            let p = s.run_point(i).unwrap().to_vec();
            s.add_point(i, &p).unwrap();
        }
        s.fit().expect("fit");
        s
    }

    /// What the fit worker sends (`chartData`) is what the main thread's `Charts` reads back,
    /// and anything else is refused by name rather than drawn wrong.
    #[wasm_bindgen_test]
    fn chart_data_crosses_threads_and_garbage_is_refused() {
        use wheelrail::wasm::charts::ChartData;
        use wheelrail::wasm::Charts;
        let s = marr_fitted();
        let cd = s.chart_data().expect("chart data");
        let meta = get(&cd, "meta").as_string().expect("meta is a string");
        let data = js_sys::Float64Array::from(get(&cd, "data")).to_vec();
        let c = ChartData::unpack(&meta, &data).expect("unpack");
        assert_eq!(
            c.pack(),
            (meta.clone(), data.clone()),
            "pack ∘ unpack is the identity"
        );
        assert_eq!(
            (c.t.len(), c.density.len(), c.meta.names.clone()),
            (2101, 2101, vec!["marr".to_string()])
        );
        assert_eq!(c.edges.len(), 11, "10 bins");
        assert!(c.meta.fft_stochastic && c.fft_mean.len() == c.freq.len());
        // small: the chart numbers, not the 16 trajectories of 41 series
        assert!(data.len() < 2101 * 20, "{} numbers", data.len());
        assert!(Charts::new(&meta, &data).is_ok());
        let short = &data[..data.len() - 1];
        assert!(message(Charts::new(&meta, short).err().unwrap()).starts_with("charts"));
        let mut longer = data.clone();
        longer.push(0.0);
        assert!(message(Charts::new(&meta, &longer).err().unwrap()).starts_with("charts"));
        assert!(message(Charts::new("{}", &data).err().unwrap()).starts_with("charts"));
        assert!(message(Charts::new(&meta, &[1e300]).err().unwrap()).starts_with("charts"));
    }

    /// The build-time first picture's path (www/first-picture.js): the heatmap's numbers of a
    /// study read back into a `Charts` of the heatmap alone, which gives the same numbers again
    /// and refuses the other charts by name; a cut file is refused.
    #[wasm_bindgen_test]
    fn the_heatmaps_numbers_make_charts_of_the_heatmap_alone() {
        use wheelrail::wasm::Charts;
        let packed = |o: &JsValue| {
            let data = js_sys::Float64Array::from(get(o, "data")).to_vec();
            (get(o, "meta").as_string().expect("meta"), data)
        };
        let (meta, data) = packed(&marr_fitted().chart_data().expect("chart data"));
        let whole = Charts::new(&meta, &data).expect("charts");
        let (hm, hd) = packed(&whole.heatmap_data().expect("heatmap data"));
        assert!(hd.len() < data.len(), "{} of {} numbers", hd.len(), data.len());
        let alone = Charts::from_heatmap(&hm, &hd).expect("reads back");
        assert!(alone.is_heatmap_only() && !whole.is_heatmap_only());
        assert_eq!(packed(&alone.heatmap_data().unwrap()), (hm.clone(), hd.clone()));
        let e = message(alone.svg("series", 640.0, 360.0).err().unwrap());
        assert!(
            e.starts_with("svg: these charts hold the heatmap's numbers alone"),
            "{e}"
        );
        assert!(whole.svg("series", 640.0, 360.0).is_ok());
        let cut = &hd[..hd.len() - 1];
        assert!(message(Charts::from_heatmap(&hm, cut).err().unwrap()).starts_with("charts"));
    }

    /// The page's fit: pdfInputs in the fit worker, pdfPart in other
    /// workers' Studies of the same config, finishFit; the same report and
    /// chart data as `fit` in one piece. Broken parts are refused by name.
    #[wasm_bindgen_test]
    fn a_fit_spread_over_workers_equals_the_fit_in_one_piece() {
        let whole = marr_fitted();
        let mut spread = marr_fitted();
        let worker = Study::new(js_sys::JSON::parse(r#"{"preset": "marr"}"#).unwrap()).expect("marr");
        for output in [None, Some("F_n".to_string())] {
            let mut one = marr_fitted();
            let summary = |v: JsValue| js_sys::JSON::stringify(&v).unwrap();
            let expected = summary(match &output {
                Some(o) => one.refit(o).unwrap(),
                None => one.fit().unwrap(),
            });
            let inputs = spread.pdf_inputs(output.clone(), 2).unwrap();
            let rows = get(&inputs, "rows").as_f64().unwrap() as usize;
            let (lo, hi) = (
                get(&inputs, "lo").as_f64().unwrap(),
                get(&inputs, "hi").as_f64().unwrap(),
            );
            let coef = js_sys::Float64Array::from(get(&inputs, "coef")).to_vec();
            let blocks: Vec<(usize, usize)> = serde_wasm_bindgen::from_value(get(&inputs, "blocks")).unwrap();
            assert_eq!((rows, blocks.len()), (5, 2));
            let mut parts = Vec::new();
            for (t0, tc) in blocks {
                let part = worker
                    .pdf_part(&coef[t0 * rows..(t0 + tc) * rows], rows, lo, hi)
                    .unwrap();
                parts.extend(part.to_vec());
            }
            let json = |s: &Study| js_sys::JSON::stringify(&s.report().unwrap()).unwrap();
            let data = |s: &Study| js_sys::Float64Array::from(get(&s.chart_data().unwrap(), "data")).to_vec();
            // as the fit worker does it, prepareFit while the parts are computed, and without it
            for prepared in [true, false] {
                if prepared {
                    spread.prepare_fit(output.clone()).unwrap();
                }
                let s = summary(spread.finish_fit(output.clone(), &parts).unwrap());
                assert_eq!(json(&spread), json(&one), "{output:?}, prepared {prepared}");
                assert_eq!(data(&spread), data(&one));
                assert_eq!(s, expected);
                if output.is_none() {
                    assert_eq!(json(&spread), json(&whole));
                }
            }
            // prepared for another output: the finish computes its own statistics
            let other = if output.is_none() { "F_n" } else { "mu_total" };
            spread.prepare_fit(Some(other.into())).unwrap();
            spread.finish_fit(output.clone(), &parts).unwrap();
            assert_eq!(json(&spread), json(&one), "{output:?} after another's prepareFit");
        }
        assert!(message(spread.prepare_fit(Some("nothing".into())).err().unwrap()).starts_with("output"));
        assert!(message(spread.finish_fit(None, &[1.0, 2.0]).err().unwrap()).starts_with("pdf"));
        assert!(message(spread.finish_fit(None, &[]).err().unwrap()).starts_with("pdf"));
        assert!(
            message(worker.pdf_part(&[1.0, 2.0, 3.0], 2, 0.0, 1.0).err().unwrap())
                .starts_with("coefficients")
        );
        assert!(message(worker.pdf_part(&[1.0; 10], 5, 1.0, 0.0).err().unwrap()).starts_with("range"));
        assert!(message(spread.pdf_inputs(Some("nothing".into()), 2).err().unwrap()).starts_with("output"));
    }

    /// The main thread keeps only the chosen output for the provisional picture.
    #[wasm_bindgen_test]
    fn noted_runs_feed_the_provisional_picture_only() {
        let mut s =
            Study::new(js_sys::JSON::parse(r#"{"preset": "marr", "output": "F_n"}"#).unwrap()).expect("marr");
        let det = s.run_deterministic().unwrap();
        s.note_deterministic(&det).unwrap();
        let p = s.run_point(3).unwrap();
        s.note_point(3, &p).unwrap();
        assert_eq!((s.noted(), s.received()), (2, 0), "noted, not added for a fit");
        // what is noted is the run's sample times and its chosen output, as the plan computes them
        let cfg =
            wheelrail::study::StudyConfig::from_json(serde_json::json!({"preset": "marr", "output": "F_n"}));
        let plan = wheelrail::study::StudyPlan::new(cfg.unwrap()).unwrap();
        for (i, run) in [
            (None, plan.run_deterministic().unwrap()),
            (Some(3), plan.run_point(3).unwrap()),
        ] {
            let (t, row) = s.noted_output(i).expect("noted");
            assert_eq!(t, run.t, "{i:?}: times");
            assert_eq!(row, run.get(wheelrail::model::Output::FN).to_vec(), "{i:?}: F_n");
        }
        assert!(s.noted_output(Some(2)).is_none());
        assert!(message(s.note_point(99, &p).err().unwrap()).starts_with("point"));
        let short = js_sys::Float64Array::from(&p.to_vec()[..p.length() as usize - 1]);
        assert!(message(s.note_point(0, &short).err().unwrap()).starts_with("point"));
        let bad = js_sys::Float64Array::from(&[2.0, 0.0, 1.0][..]);
        assert!(message(s.note_deterministic(&bad).err().unwrap()).starts_with("deterministic"));
        assert!(message(
            s.note_deterministic(&js_sys::Float64Array::new_with_length(0))
                .err()
                .unwrap()
        )
        .starts_with("deterministic"));
    }

    /// A Monte Carlo check from output-only runs (what the page posts) equals one from whole runs.
    #[wasm_bindgen_test]
    fn monte_carlo_from_the_output_alone_equals_from_whole_runs() {
        let cfg = || js_sys::JSON::parse(r#"{"preset": "marr", "runs": 3}"#).unwrap();
        let mut worker = Study::new(cfg()).expect("marr");
        let mut whole = marr_fitted();
        let mut series = marr_fitted();
        whole.start_monte_carlo(3.0).unwrap();
        series.start_monte_carlo(3.0).unwrap();
        for k in 0..3 {
            let a = worker.run_monte_carlo(k).unwrap().to_vec();
            let b = worker.run_monte_carlo_series(k).unwrap().to_vec();
            assert_eq!(b.len(), 1 + 2 * 2101, "t and one output");
            whole.add_monte_carlo(k, &a).unwrap();
            series.add_monte_carlo(k, &b).unwrap();
        }
        let a = js_sys::JSON::stringify(&whole.finish_monte_carlo().unwrap()).unwrap();
        let b = js_sys::JSON::stringify(&series.finish_monte_carlo().unwrap()).unwrap();
        assert_eq!(a, b);
        let ca = whole.mc_chart_data().unwrap();
        let cb = series.mc_chart_data().unwrap();
        assert_eq!(
            js_sys::Float64Array::from(get(&ca, "data")).to_vec(),
            js_sys::Float64Array::from(get(&cb, "data")).to_vec()
        );
        // a refit for another output drops the check (it compared the previous output)
        series.refit("F_n").unwrap();
        assert!(message(series.mc_chart_data().err().unwrap()).starts_with("runs"));
    }

    /// The live preview's run is the deterministic run of the same values:
    /// its output and μ_total equal runDeterministic's, bit for bit; a bad
    /// `set` is refused naming the id.
    #[wasm_bindgen_test]
    fn preview_runs_the_deterministic_model_and_names_a_bad_id() {
        use wheelrail::wasm::preview::{run_preview, PreviewRun};
        let set = |json: &str| js_sys::JSON::parse(json).unwrap();
        let run = PreviewRun::unpack("run", &run_preview(set("{}"), "F_n").unwrap().to_vec()).unwrap();
        let study = Study::new(set(r#"{"preset": "marr"}"#)).unwrap();
        let flat = study.run_deterministic().unwrap().to_vec();
        let n = run.t.len();
        assert_eq!(flat[0] as usize, n);
        let series =
            |o: wheelrail::model::Output| flat[1 + n + n * o as usize..1 + 2 * n + n * o as usize].to_vec();
        assert_eq!(run.output, series(wheelrail::model::Output::FN));
        assert_eq!(run.mu_total, series(wheelrail::model::Output::MuTotal));
        assert!(run.steps > 0);
        let faster = PreviewRun::unpack(
            "run",
            &run_preview(set(r#"{"train_speed": 30}"#), "F_n")
                .unwrap()
                .to_vec(),
        )
        .unwrap();
        assert_ne!(faster.mu_total, run.mu_total);
        for (json, field) in [
            (r#"{"marr": -1}"#, "marr:"),
            (r#"{"no_such_param": 1}"#, "no_such_param:"),
            (r#"{"train_speed": "fast"}"#, "train_speed:"),
            ("[1, 2]", "set:"),
        ] {
            let m = message(run_preview(set(json), "mu_total").err().expect("refused"));
            assert!(m.starts_with(field), "{json}: {m}");
        }
        assert!(message(run_preview(set("{}"), "nothing").err().unwrap()).starts_with("output"));
    }

    /// JSON values equal as numbers (a JS number crosses back as an integer where it is one).
    fn same(a: &serde_json::Value, b: &serde_json::Value) -> bool {
        use serde_json::Value::*;
        match (a, b) {
            (Number(x), Number(y)) => x.as_f64() == y.as_f64(),
            (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q)),
            (Object(x), Object(y)) => {
                x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
            }
            _ => a == b,
        }
    }

    /// The adaptive study driven through the boundary as the page drives it (the pool's
    /// `runFresh`, the fit worker's `refine*`) gives the study's own report; out-of-turn calls
    /// are refused by name.
    #[wasm_bindgen_test]
    fn the_adaptive_study_through_the_boundary_is_the_studys() {
        use wheelrail::study::{adaptive_study, Silent, StudyConfig};
        let cfg = r#"{"preset": "marr", "adaptive": true, "set": {"t_end": 1}}"#;
        let mut s = Study::new(js_sys::JSON::parse(cfg).unwrap()).expect("adaptive marr");
        assert!(message(s.refine_next().err().expect("not begun")).starts_with("adaptive:"));
        let det = s.run_deterministic().unwrap().to_vec();
        s.add_deterministic(&det).unwrap();
        assert!(message(s.refine_begin().err().expect("runs missing")).starts_with("points:"));
        for i in 0..s.n_points() {
            let p = s.run_point(i).unwrap().to_vec();
            s.add_point(i, &p).unwrap();
        }
        s.fit().expect("the first picture");
        s.refine_begin().expect("begin");
        let mut batches = 0;
        loop {
            let next = s.refine_next().expect("next");
            if next.is_null() {
                break;
            }
            let start = get(&next, "start").as_f64().unwrap() as usize;
            let count = get(&next, "count").as_f64().unwrap() as usize;
            assert!(message(s.refine_feed().err().expect("runs missing")).starts_with("runs:"));
            let stray = s.run_fresh(start + count).unwrap().to_vec();
            assert!(message(
                s.refine_add(start + count, &stray)
                    .err()
                    .expect("outside the batch")
            )
            .starts_with("point:"));
            // in any order, as two workers deliver them
            for k in (start..start + count).rev() {
                let y = s.run_fresh(k).unwrap().to_vec();
                s.refine_add(k, &y).unwrap();
            }
            s.refine_feed().expect("feed");
            batches += 1;
        }
        let summary = s.refine_finish().expect("finish");
        assert_eq!(get(&summary, "complete").as_bool(), Some(true));
        assert!(s.is_refined());
        let got: serde_json::Value = serde_wasm_bindgen::from_value(s.report().unwrap()).unwrap();
        let want = adaptive_study(
            &StudyConfig::from_json(serde_json::from_str(cfg).unwrap()).unwrap(),
            &Silent,
        )
        .unwrap();
        let want = serde_json::to_value(&want).unwrap();
        let differ: Vec<&String> = want
            .as_object()
            .unwrap()
            .keys()
            .filter(|k| !same(&got[k.as_str()], &want[k.as_str()]))
            .collect();
        assert!(
            differ.is_empty(),
            "the boundary's report is the study's, but not in {differ:?}"
        );
        assert_eq!(batches, want["rounds"].as_array().unwrap().len());
        assert_eq!(get(&summary, "runs").as_f64(), want["runs"].as_f64());
        // the charts now draw the adaptive report, with its stated errors
        let cd = s.chart_data().unwrap();
        let meta = get(&cd, "meta").as_string().unwrap();
        let c = wheelrail::wasm::charts::ChartData::unpack(
            &meta,
            &js_sys::Float64Array::from(get(&cd, "data")).to_vec(),
        )
        .unwrap();
        assert_eq!(c.pdf_error.len(), c.t.len());
        // a study that is not adaptive runs no fresh point
        let plain = Study::new(js_sys::JSON::parse(r#"{"preset": "marr"}"#).unwrap()).unwrap();
        assert!(message(plain.run_fresh(0).err().expect("not adaptive")).starts_with("adaptive:"));
    }
}
