//! Where a parameter sits in a module tree, for every pass that goes parameter by parameter: the
//! weights file's names (`weights.rs`), the init streams (`init.rs`) and the trainer's gradients
//! and Adam moments. One walker keeps the path of fields and the type of each container on the
//! way down; a pass sees each float parameter with its [`ParamPath`] ([`visit`], [`map`]).

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::Tensor;

/// The fields from the root to a parameter, and the type holding each (`"Struct:Linear"`, …).
#[derive(Debug, Default, Clone)]
pub struct ParamPath {
    fields: Vec<String>,
    containers: Vec<String>,
}

impl ParamPath {
    /// The fields, root first (the last one is the parameter's own name).
    pub fn fields(&self) -> &[String] {
        &self.fields
    }

    /// `a.b.weight`: the key of the parameter (the init streams' and the Adam moments').
    pub fn dotted(&self) -> String {
        self.fields.join(".")
    }

    /// The parameter's own field name (`weight`, `gamma`, …).
    pub fn name(&self) -> &str {
        self.fields.last().map_or("", String::as_str)
    }

    /// The type of the layer holding the parameter (`"Struct:Linear"`, `"Struct:LayerNorm"`, …).
    pub fn layer(&self) -> &str {
        self.containers.last().map_or("", String::as_str)
    }
}

/// A pass that reads each float parameter.
pub trait ParamVisitor {
    fn param<const D: usize>(&mut self, at: &ParamPath, param: &Param<Tensor<D>>);
}

/// A pass that replaces each float parameter.
pub trait ParamMapper {
    fn param<const D: usize>(
        &mut self,
        at: &ParamPath,
        param: Param<Tensor<D>>,
    ) -> Param<Tensor<D>>;
}

struct Walk<'a, P> {
    at: ParamPath,
    pass: &'a mut P,
}

impl<P> Walk<'_, P> {
    fn enter(&mut self, name: &str, container: &str) {
        self.at.fields.push(name.to_string());
        self.at.containers.push(container.to_string());
    }

    fn exit(&mut self) {
        self.at.fields.pop();
        self.at.containers.pop();
    }
}

impl<P: ParamVisitor> ModuleVisitor for Walk<'_, P> {
    fn enter_module(&mut self, name: &str, container: &str) {
        self.enter(name, container);
    }
    fn exit_module(&mut self, _: &str, _: &str) {
        self.exit();
    }
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.pass.param(&self.at, param);
    }
}

impl<P: ParamMapper> ModuleMapper for Walk<'_, P> {
    fn enter_module(&mut self, name: &str, container: &str) {
        self.enter(name, container);
    }
    fn exit_module(&mut self, _: &str, _: &str) {
        self.exit();
    }
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        self.pass.param(&self.at, param)
    }
}

/// Runs `pass` on every float parameter of `module`, in burn's visiting order.
pub fn visit<M: Module, P: ParamVisitor>(module: &M, pass: &mut P) {
    module.visit(&mut Walk {
        at: ParamPath::default(),
        pass,
    });
}

/// `module` with every float parameter replaced by `pass`, in burn's visiting order.
pub fn map<M: Module, P: ParamMapper>(module: M, pass: &mut P) -> M {
    module.map(&mut Walk {
        at: ParamPath::default(),
        pass,
    })
}
