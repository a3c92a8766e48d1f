//! The weights file: bit-identical round trip, and a named error for every malformed case.

mod common;
use std::collections::HashMap;

use common::*;
use dpwm::rng::Rng;
use dpwm::{Error, Model};
use safetensors::{Dtype, SafeTensors, tensor::TensorView};

fn predictions(m: &Model) -> Vec<f32> {
    let mut rng = Rng::new(14);
    let obs = values(&mut rng, 2 * 18);
    let (a, b) = (values(&mut rng, 5 * 6), values(&mut rng, 50 * 6));
    m.predict(&obs, &[&a, &b]).unwrap()
}

#[test]
fn round_trip_is_bit_identical() {
    for kind in ["dpwm", "one_step", "adm"] {
        let mut m = model(kind, "cpu-small", "cheetah-run", 21);
        m.meta.normalizer =
            Some(dpwm::Normalizer::fit(&values(&mut Rng::new(1), 18 * 50), 18).unwrap());
        m.meta.provenance.steps = 1234;
        let bytes = m.to_bytes().unwrap();
        let loaded = Model::from_bytes(&bytes, &device()).unwrap();
        assert_eq!(loaded.meta, m.meta, "{kind}");
        assert_eq!(predictions(&loaded), predictions(&m), "{kind}");
        assert_eq!(loaded.to_bytes().unwrap(), bytes, "{kind}");
    }
}

#[test]
fn pixel_round_trip() {
    let m = model("dpwm", "cpu-small", "pong", 22);
    let loaded = Model::from_bytes(&m.to_bytes().unwrap(), &device()).unwrap();
    let frame = vec![0.5f32; 3 * 160 * 160];
    let a = [0.0, 1.0, 2.0, 3.0];
    assert_eq!(
        loaded.predict(&frame, &[&a]).unwrap(),
        m.predict(&frame, &[&a]).unwrap()
    );
}

#[test]
fn save_and_load_a_file() {
    let dir = std::env::temp_dir().join(format!("dpwm-weights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.safetensors");
    let m = model("adm", "cpu-small", "cheetah-run", 23);
    m.save(&path).unwrap();
    assert!(
        !path.with_extension("safetensors.tmp").exists(),
        "no temporary file is left"
    );
    assert_eq!(
        predictions(&Model::load(&path, &device()).unwrap()),
        predictions(&m)
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// Rewrites a file: `edit` gets the tensors (name, dtype, shape, bytes) and the metadata JSON.
fn rewrite(
    bytes: &[u8],
    edit: impl FnOnce(&mut Vec<(String, Dtype, Vec<usize>, Vec<u8>)>, &mut String),
) -> Vec<u8> {
    let file = SafeTensors::deserialize(bytes).unwrap();
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let mut json = header.metadata().as_ref().unwrap()["dpwm"].clone();
    let mut tensors: Vec<_> = file
        .tensors()
        .into_iter()
        .map(|(n, v)| (n, v.dtype(), v.shape().to_vec(), v.data().to_vec()))
        .collect();
    edit(&mut tensors, &mut json);
    let views: Vec<_> = tensors
        .iter()
        .map(|(n, d, s, b)| (n.clone(), TensorView::new(*d, s.clone(), b).unwrap()))
        .collect();
    safetensors::serialize(views, Some(HashMap::from([("dpwm".to_string(), json)]))).unwrap()
}

fn load_error(bytes: &[u8]) -> String {
    match Model::from_bytes(bytes, &device()) {
        Ok(_) => panic!("a malformed file was accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_error(bytes: &[u8], needle: &str) {
    let msg = load_error(bytes);
    assert!(
        msg.contains(needle),
        "error '{msg}' does not mention '{needle}'"
    );
}

#[test]
fn malformed_files_are_refused_by_name() {
    let good = model("dpwm", "cpu-small", "cheetah-run", 24)
        .to_bytes()
        .unwrap();
    let name = "dynamics.head.weight";

    assert_error(&good[..good.len() / 2], "truncated");
    assert_error(&good[..5], "truncated");
    assert_error(b"", "truncated");

    assert_error(
        &rewrite(&good, |t, _| t.retain(|x| x.0 != name)),
        &format!("missing tensor '{name}'"),
    );
    assert_error(
        &rewrite(&good, |t, _| {
            t.push(("extra.weight".into(), Dtype::F32, vec![2], vec![0; 8]))
        }),
        "unexpected tensor 'extra.weight' (1 tensors this model does not have)",
    );
    assert_error(
        &rewrite(&good, |t, _| {
            let x = t.iter_mut().find(|x| x.0 == name).unwrap();
            x.2 = vec![x.2[1], x.2[0]];
        }),
        &format!("tensor '{name}' has shape [256, 18], expected [18, 256]"),
    );
    assert_error(
        &rewrite(&good, |t, _| {
            let x = t.iter_mut().find(|x| x.0 == name).unwrap();
            x.1 = Dtype::I32;
        }),
        &format!("tensor '{name}' has dtype I32"),
    );
    assert_error(
        &rewrite(&good, |t, _| {
            let x = t.iter_mut().find(|x| x.0 == name).unwrap();
            x.3[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
        }),
        "non-finite",
    );
    assert_error(
        &rewrite(&good, |_, j| {
            *j = j.replace("\"format_version\":1", "\"format_version\":99")
        }),
        "unknown format version 99",
    );
    assert_error(
        &rewrite(&good, |_, j| *j = j[..j.len() - 3].to_string()),
        "metadata does not parse",
    );
    assert_error(
        &rewrite(&good, |_, j| {
            *j = j.replacen("\"kind\":\"dpwm\"", "\"kind\":\"adm\"", 1)
        }),
        "disagree",
    );
    let foreign = safetensors::serialize(
        vec![(
            "w".to_string(),
            TensorView::new(Dtype::F32, vec![1], &[0; 4]).unwrap(),
        )],
        None,
    )
    .unwrap();
    assert_error(&foreign, "not a dpwm weights file");
    // Errors are values, never panics.
    assert!(matches!(
        Model::from_bytes(&good[..100], &device()),
        Err(Error::Weights(_))
    ));
}
