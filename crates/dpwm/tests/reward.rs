//! The planner's reward functions against dm_control's own: random states of each task with the
//! reward dm_control gave them (`tests/rewards.json`, printed by `scripts/planar-bodies.py
//! --fixture` through MuJoCo).

use dpwm::Reward;

#[test]
fn rewards_match_dm_control() {
    let text = include_str!("rewards.json");
    let fixture: serde_json::Value = serde_json::from_str(text).unwrap();
    for task in dpwm::reward::TASKS {
        let reward = Reward::for_env(task).unwrap();
        let rows = fixture[task].as_array().unwrap();
        assert_eq!(rows.len(), 64, "{task}");
        let mut partial = 0;
        for (i, row) in rows.iter().enumerate() {
            let state: Vec<f32> = (row["state"].as_array().unwrap().iter())
                .map(|v| v.as_f64().unwrap() as f32)
                .collect();
            let expected = row["reward"].as_f64().unwrap();
            let got = reward.of(&state) as f64;
            assert!(
                (got - expected).abs() < 1e-5,
                "{task} state {i}: {got} vs dm_control's {expected}"
            );
            partial += usize::from(expected > 0.0 && expected < 1.0);
        }
        assert!(
            partial >= 8,
            "{task}: the fixture covers the rewards' slopes ({partial} states)"
        );
    }
}

#[test]
fn tasks_without_a_reward_are_named() {
    let err = Reward::for_env("humanoid-walk").unwrap_err().to_string();
    assert!(
        err.contains("humanoid-walk") && err.contains("cheetah-run"),
        "{err}"
    );
}
