//! `model.frames` (pixels, beyond the paper): a DPWM that reads `o_{t−1}, o_t`. Its inputs are
//! the frames before each window's start (the first repeated before the episode's), a one-frame
//! model warm-starts it exactly, and it trains and evaluates like any other. A run with a skip
//! path (`model.skip`) starts the same way from a model without one.

use dpwm::{ModelConfig, Numerics};
use dpwm_trainer::config::{EvalConfig, ModelSpec, RunConfig, TrainConfig};
use dpwm_trainer::data::Dataset;
use dpwm_trainer::episode::Slice;
use dpwm_trainer::object_scores::rgb;
use dpwm_trainer::play::{self, Script};
use dpwm_trainer::windows::{Window, batch, model_input, observation};
use dpwm_trainer::{episode, eval, train};

mod common;
use common::{collect_pong, tmp};

/// A `C×H×W` frame in `[0, 1]` as the `H×W×3` bytes it was read from.
fn rgb_bytes(chw: &[f32]) -> Vec<u8> {
    rgb(chw, 3, 160, 160)
}

fn flex() -> burn::tensor::Device {
    burn::tensor::Device::flex()
}

/// A cpu-small Pong DPWM with two small conv blocks, reading `frames` frames.
fn run(data: &Dataset, frames: usize, steps: u64) -> RunConfig {
    let mut config = ModelConfig::preset("dpwm", "cpu-recipe", "pong").unwrap();
    if let ModelConfig::Dpwm(c) = &mut config {
        c.pixel_codec.channels = vec![8, 8];
        c.frames = frames;
    }
    RunConfig {
        name: format!("frames{frames}"),
        data: data.dir.clone(),
        model: ModelSpec {
            kind: "dpwm".into(),
            config: Some(config),
            ..Default::default()
        },
        train: TrainConfig {
            steps,
            batch: 4,
            k_max: 8,
            checkpoint_every: 10,
            ..Default::default()
        },
        eval: EvalConfig {
            horizons: vec![1, 4],
            curve: vec![2],
            windows: 4,
            batch: 4,
            ..Default::default()
        },
    }
}

#[test]
fn a_two_frame_model_reads_the_frame_before_and_starts_from_a_one_frame_one() {
    let dir = tmp("frames");
    collect_pong(1, 1, 40, &dir.join("data"));
    let data = Dataset::load(&dir.join("data")).unwrap();
    let (space, e) = (data.obs_space, &data.train[0]);

    // The input at t is o_{t−1}, o_t; before the episode's start, o_0 is repeated.
    let obs = |t| observation(e, t, space);
    assert_eq!(model_input(e, 5, space, 2), [obs(4), obs(5)].concat());
    assert_eq!(model_input(e, 0, space, 2), [obs(0), obs(0)].concat());
    assert_eq!(model_input(e, 5, space, 1), obs(5));
    let w = Window {
        episode: 0,
        start: 5,
        k: 3,
    };
    let b = batch(&data.train, &[w], (space, 2), data.action_space, &flex());
    assert_eq!(b.obs.dims(), [1, 2 * space.numel()]);
    assert_eq!(b.target.dims(), [1, space.numel()]);

    // A one-frame model, then a two-frame run from it whose learning rate cannot move an f32
    // weight: it predicts as the one-frame model whatever the earlier frame is.
    let base_dir = dir.join("base");
    let base = train::train(&run(&data, 1, 2), &data, &base_dir, &flex(), false, None).unwrap();
    let mut c = run(&data, 2, 1);
    c.train.init = Some(base_dir.join("model.safetensors"));
    (c.train.lr, c.train.lr_min) = (1e-30, 1e-30);
    let mut tuned = train::train(&c, &data, &dir.join("tuned"), &flex(), false, None).unwrap();
    let mut base = base.model;
    assert_eq!(tuned.model.config().frames(), 2);
    assert_eq!(tuned.model.obs_len(), 2 * base.obs_len());
    let first = &tuned.model.tensor_shapes()[0];
    assert_eq!(
        first.1,
        [8, 6, 4, 4],
        "{first:?}: E's first convolution reads 6 channels"
    );
    for m in [&mut base, &mut tuned.model] {
        m.set_numerics(Numerics::Exact).unwrap();
    }
    let actions = [1.0f32, 2.0, 3.0, 0.0];
    let one = base.predict(&obs(9), &[&actions]).unwrap();
    for before in [obs(8), obs(30), vec![0.0; space.numel()]] {
        let two = tuned.model.predict(&[before, obs(9)].concat(), &[&actions]);
        let gap = one.iter().zip(two.unwrap()).map(|(a, b)| (a - b).abs());
        assert!(gap.fold(0f32, f32::max) < 1e-6);
    }
    // One frame is not a two-frame model's input: refused, naming the lengths.
    let e = tuned.model.predict(&obs(9), &[&actions]).unwrap_err();
    assert!(
        e.to_string().contains(&(2 * space.numel()).to_string()),
        "{e}"
    );

    // Trained further it reads o_{t−1}, and evaluates like any model.
    let mut c = run(&data, 2, 3);
    c.train.init = Some(base_dir.join("model.safetensors"));
    let moved = train::train(&c, &data, &dir.join("moved"), &flex(), false, None).unwrap();
    let p = |before: &[f32]| {
        let input = [before, &obs(9)[..]].concat();
        moved.model.predict(&input, &[&actions]).unwrap()
    };
    let blank = vec![0.0; space.numel()];
    assert!(
        p(&obs(8)) != p(&blank),
        "the earlier frame matters once trained"
    );
    let horizons = c.eval.all_horizons();
    let r = eval::evaluate(&moved.model, "frames2", &data, &horizons, &c.eval).unwrap();
    assert!(
        r.scores
            .iter()
            .all(|h| h.windows > 0 && h.mse_raw.is_finite())
    );

    // The page's export puts the frame before o_0 first, and re-anchors on the model's own
    // last two frames; its pictures go where asked, into a folder made for them.
    let pictures = dir.join("pictures/new/frames.png");
    let slice = Slice {
        episode: 0,
        start: 3,
        steps: 6,
        reanchor: &[1, 4],
        pictures: Some(&pictures),
    };
    let ep = episode::export(&moved.model, &data, &slice, &dir.join("page")).unwrap();
    assert_eq!(
        (ep.before, ep.native_mse.len(), ep.reanchored.len()),
        (1, 6, 2)
    );
    let gz = std::fs::read(dir.join("page/frames.rgb.gz")).unwrap();
    let mut frames = vec![];
    std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(&gz[..]), &mut frames).unwrap();
    let n = space.numel();
    assert_eq!(frames.len(), (1 + 6 + 1) * n);
    let eval_obs = |t| rgb_bytes(&observation(&data.eval[0], t, space));
    assert!(frames[..n] == eval_obs(2)[..] && frames[n..2 * n] == eval_obs(3)[..]);
    assert!(std::fs::read(&pictures).unwrap().starts_with(b"\x89PNG"));

    // Play as the page runs it: scripted actions, re-anchored on the model's own frames.
    let shot = dir.join("play.png");
    let rule = play::Rule {
        every: 8,
        early: 0,
        snap: None,
    };
    let p = play::play(
        &moved.model,
        &data,
        (3, 20),
        play::Rule {
            every: 8,
            early: 4,
            snap: Some(0.5),
        },
        Script::UpDown,
        &[10, 20],
        Some(&shot),
    );
    let p = p.unwrap();
    assert_eq!((p.starts.len(), p.at.len(), p.at[1].t), (3, 2, 20));
    let share = |f: &play::Found| [f.agent, f.opponent, f.both_paddles, f.ball, f.ball_moving];
    assert!(
        p.at.iter()
            .flat_map(share)
            .all(|v| (0.0..=1.0).contains(&v))
    );
    // The longest moving streak of each start fits in its steps, and a 10-step moving ball at
    // t = 20 is a streak of at least 9 moves.
    assert_eq!(p.longest_moving.len(), 3);
    assert!(p.longest_moving.iter().all(|&n| n <= 20));
    let flat_within = p.longest_flat.iter().zip(&p.longest_moving);
    assert!(flat_within.into_iter().all(|(f, m)| f <= m));
    let moving = p.at[1].ball_moving * 3.0;
    assert!(p.longest_moving.iter().filter(|&&n| n >= 9).count() as f64 >= moving);
    // Over every step, the imagined frames and the recorded ones: shares, and the opponent
    // counted once at each step, with the ball or without.
    for o in [&p.over_steps, &p.recorded_over_steps] {
        let v = [
            o.both_paddles,
            o.ball,
            o.opponent_with_ball,
            o.opponent_without_ball,
        ];
        assert!(v.iter().all(|v| (0.0..=1.0).contains(v)), "{o:?}");
        let opponent = o.ball * o.opponent_with_ball + (1.0 - o.ball) * o.opponent_without_ball;
        assert!(o.both_paddles <= opponent + 1e-9, "{o:?}");
        assert!((0.0..=o.ball).contains(&o.ball_as_pong), "{o:?}");
    }
    assert!(p.table().contains("most steps in a row") && p.table().contains("recorded: both"));
    assert!(std::fs::read(&shot).unwrap().starts_with(b"\x89PNG"));
    let e = play::play(&moved.model, &data, (3, 60), rule, Script::Up, &[10], None);
    assert!(e.unwrap_err().to_string().contains("longer than 60 steps"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn frames_are_for_pixels_at_most_four_and_unnamed_when_one() {
    let with = |env: &str, frames: usize| {
        let mut c = ModelConfig::preset("dpwm", "cpu-recipe", env).unwrap();
        if let ModelConfig::Dpwm(d) = &mut c {
            d.frames = frames;
        }
        c
    };
    let e = with("hopper-hop", 2).validate().unwrap_err().to_string();
    assert!(e.contains("frames > 1 is for pixel observations"), "{e}");
    let e = with("pong", 5).validate().unwrap_err().to_string();
    assert!(e.contains("frames = 5 is outside 1..=4"), "{e}");
    with("pong", 4).validate().unwrap();
    // One frame (the paper's E) is not written, so one-frame weights files stay as they were.
    let json = |c: &ModelConfig| serde_json::to_string(c).unwrap();
    assert!(!json(&with("pong", 1)).contains("frames"));
    assert!(json(&with("pong", 2)).contains("\"frames\":2"));
    assert_eq!(
        ModelConfig::from_json(&json(&with("pong", 2))).unwrap(),
        with("pong", 2)
    );
}

/// `train.init` from a one-frame model without a skip path into a two-frame run with one
/// (`model.skip = 1`, as the demo's fine-tune from its predecessor): step 0 predicts as the
/// init, and training opens the path.
#[test]
fn a_run_with_a_skip_path_starts_from_a_model_without_one() {
    let dir = tmp("skip");
    collect_pong(1, 1, 30, &dir.join("data"));
    let data = Dataset::load(&dir.join("data")).unwrap();
    let base_dir = dir.join("base");
    let base = train::train(&run(&data, 1, 2), &data, &base_dir, &flex(), false, None).unwrap();
    // A skip run from the base model, `steps` at learning rate `lr`, into `dir/out`.
    let with_skip = |steps, lr, out: &str| {
        let mut c = run(&data, 2, steps);
        if let Some(ModelConfig::Dpwm(d)) = &mut c.model.config {
            d.skip = 1;
        }
        c.train.init = Some(base_dir.join("model.safetensors"));
        (c.train.lr, c.train.lr_min) = (lr, lr);
        let trained = train::train(&c, &data, &dir.join(out), &flex(), false, None);
        trained.unwrap().model
    };
    let (still, moved) = (with_skip(1, 1e-30, "still"), with_skip(3, 1e-3, "moved"));
    let skip = still
        .tensor_shapes()
        .into_iter()
        .find(|(n, _)| n == "skip.conv.weight");
    assert_eq!(skip.unwrap().1, [8, 8, 3, 3]);
    let obs = |t| observation(&data.train[0], t, data.obs_space);
    let actions = [1.0f32, 2.0, 3.0];
    let one = base.model.predict(&obs(9), &[&actions]).unwrap();
    let input = [obs(8), obs(9)].concat();
    assert_eq!(still.predict(&input, &[&actions]).unwrap(), one);
    let gap = |p: Vec<f32>| {
        one.iter()
            .zip(p)
            .map(|(a, b)| (a - b).abs())
            .fold(0f32, f32::max)
    };
    assert!(gap(moved.predict(&input, &[&actions]).unwrap()) > 1e-6);
    std::fs::remove_dir_all(dir).unwrap();
}

/// `train.init` from a two-frame model into a run with a ball head (`model.ball`, the demo's
/// issue-42 fine-tune): step 0 predicts as the init, the head's loss joins the squared error
/// with its weight, and the weight without a head is refused by name; serves scored against
/// their mirror image train with the serving line and are refused by name without it.
#[test]
fn a_run_with_a_ball_head_starts_from_a_model_without_one() {
    let dir = tmp("ball");
    collect_pong(1, 1, 30, &dir.join("data"));
    let data = Dataset::load(&dir.join("data")).unwrap();
    let base_dir = dir.join("base");
    let base = train::train(&run(&data, 2, 2), &data, &base_dir, &flex(), false, None).unwrap();
    let with_ball = |weight: f64, out: &str| {
        let mut c = run(&data, 2, 1);
        if let Some(ModelConfig::Dpwm(d)) = &mut c.model.config {
            d.ball = true;
        }
        c.train.init = Some(base_dir.join("model.safetensors"));
        (c.train.lr, c.train.lr_min, c.train.ball_weight) = (1e-30, 1e-30, weight);
        let t = train::train(&c, &data, &dir.join(out), &flex(), false, None).unwrap();
        let csv = std::fs::read_to_string(dir.join(out).join("metrics.csv")).unwrap();
        let loss: f64 = csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        (t.model, loss)
    };
    let ((plain, mse), (_, with_head)) = (with_ball(0.0, "plain"), with_ball(1.0, "weighted"));
    assert!(
        with_head > mse,
        "the head's loss is added: {with_head} vs {mse}"
    );
    let space = data.obs_space;
    let input = model_input(&data.train[0], 9, space, 2);
    let actions = [1.0f32, 2.0, 3.0, 0.0];
    let (p, q) = (
        plain.predict(&input, &[&actions]),
        base.model.predict(&input, &[&actions]),
    );
    let gap = p
        .unwrap()
        .into_iter()
        .zip(q.unwrap())
        .map(|(a, b)| (a - b).abs());
    assert!(gap.fold(0f32, f32::max) < 1e-4);

    let mut c = run(&data, 2, 1);
    c.train.ball_weight = 1.0;
    let Err(e) = train::train(&c, &data, &dir.join("refused"), &flex(), false, None) else {
        panic!("a ball weight without a ball head trains");
    };
    assert!(e.to_string().contains("needs model.ball = true"), "{e}");
    // Serves scored against their mirror image (`train.ball_mirror`) need the serving line.
    let mut c = run(&data, 2, 2);
    if let Some(ModelConfig::Dpwm(d)) = &mut c.model.config {
        (d.ball, d.ball_track) = (true, true);
    }
    (c.train.ball_weight, c.train.ball_mirror) = (1.0, true);
    let Err(e) = train::train(&c, &data, &dir.join("unserved"), &flex(), false, None) else {
        panic!("a mirror without the serving line trains");
    };
    assert!(
        e.to_string().contains("needs model.ball_serve = true"),
        "{e}"
    );
    if let Some(ModelConfig::Dpwm(d)) = &mut c.model.config {
        d.ball_serve = true;
    }
    train::train(&c, &data, &dir.join("mirrored"), &flex(), false, None).unwrap();
    let csv = std::fs::read_to_string(dir.join("mirrored/metrics.csv")).unwrap();
    let losses: Vec<f64> = (csv.lines().skip(1))
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(losses.len() == 2 && losses.iter().all(|l| l.is_finite() && *l > 0.0));
    std::fs::remove_dir_all(dir).unwrap();
}
