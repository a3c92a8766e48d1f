//! The one backward node of the fused ops (feature `autodiff`): each op records its forward with
//! [`record`], naming the function that turns what the forward kept and the output's gradient
//! into its inputs' gradients; the node consumes the gradient, calls it, and registers a gradient
//! for every input that is tracked.

use std::fmt;
use std::marker::PhantomData;

use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, NodeGuard, Ops, OpsKind};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Autodiff, Backend};

/// The inputs' gradients of an op with parameters `P` from the state `S` its forward kept and
/// the output's gradient; `need[i]`: whether input `i` is tracked (`None` where it is not).
pub(super) type Grads<B, P, S, const N: usize> =
    fn(P, S, FloatTensor<B>, [bool; N]) -> [Option<FloatTensor<B>>; N];

struct Node<B: Backend, P, S, const N: usize> {
    params: P,
    grads: Grads<B, P, S, N>,
    state: PhantomData<fn() -> S>,
}

impl<B: Backend, P: fmt::Debug, S, const N: usize> fmt::Debug for Node<B, P, S, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("Node").field(&self.params).finish()
    }
}

impl<B, P, S, const N: usize> Backward<B, N> for Node<B, P, S, N>
where
    B: Backend,
    P: Send + fmt::Debug + 'static,
    S: Clone + Send + fmt::Debug + 'static,
{
    type State = S;

    fn backward(self, ops: Ops<S, N>, grads: &mut Gradients, _: &mut Checkpointer) {
        let grad = grads.consume::<B>(&ops.node);
        let need = ops.parents.each_ref().map(Option::is_some);
        let inputs = (self.grads)(self.params, ops.state, grad, need);
        for (parent, grad) in ops.parents.into_iter().zip(inputs) {
            if let (Some(node), Some(grad)) = (parent, grad) {
                grads.register::<B>(node.id, grad);
            }
        }
    }
}

/// The op on `inputs` recorded on the autodiff graph of `nodes` (the inputs' guards): where one
/// is tracked, `tracked` gives the output and the state `grads` will get; otherwise `untracked`
/// gives the output alone.
pub(super) fn record<B, C, I, P, S, const N: usize>(
    nodes: [NodeGuard; N],
    inputs: I,
    (params, grads): (P, Grads<B, P, S, N>),
    tracked: impl FnOnce(I) -> (FloatTensor<B>, S),
    untracked: impl FnOnce(I) -> FloatTensor<B>,
) -> FloatTensor<Autodiff<B, C>>
where
    B: Backend,
    C: CheckpointStrategy,
    P: Send + fmt::Debug + 'static,
    S: Clone + Send + fmt::Debug + 'static,
{
    let node = Node {
        params,
        grads,
        state: PhantomData,
    };
    match node.prepare::<C>(nodes).compute_bound().stateful() {
        OpsKind::Tracked(prep) => {
            let (y, state) = tracked(inputs);
            prep.finish(state, y)
        }
        OpsKind::UnTracked(prep) => prep.finish(untracked(inputs)),
    }
}
