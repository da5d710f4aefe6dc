//! The block's dimensions, as constants for the blocks the kernel is compiled for, else at run time.

/// The block's dimensions: the states nx, the (augmented) state ns, the inputs nu, and
/// nz = ns + nu. [`Fixed`] gives them as constants (the kernel's loops then compile to straight
/// code), [`Dynamic`] at run time (any other block).
pub(super) trait Dims: Copy + std::fmt::Debug {
    fn nx(&self) -> usize;
    fn ns(&self) -> usize;
    fn nu(&self) -> usize;
    fn nz(&self) -> usize;
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Fixed<const NX: usize, const NS: usize, const NU: usize, const NZ: usize>;

impl<const NX: usize, const NS: usize, const NU: usize, const NZ: usize> Dims for Fixed<NX, NS, NU, NZ> {
    #[inline(always)]
    fn nx(&self) -> usize {
        NX
    }
    #[inline(always)]
    fn ns(&self) -> usize {
        NS
    }
    #[inline(always)]
    fn nu(&self) -> usize {
        NU
    }
    #[inline(always)]
    fn nz(&self) -> usize {
        NZ
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Dynamic {
    pub(super) nx: usize,
    pub(super) ns: usize,
    pub(super) nu: usize,
}

impl Dims for Dynamic {
    fn nx(&self) -> usize {
        self.nx
    }
    fn ns(&self) -> usize {
        self.ns
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn nz(&self) -> usize {
        self.ns + self.nu
    }
}
