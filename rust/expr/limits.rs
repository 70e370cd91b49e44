//! Size limits of an expression, so that no input can exhaust the stack or the memory.
//!
//! The recursive passes over a tree (printing, differentiation, compilation, dropping)
//! use stack in proportion to the tree's depth, and their time and memory grow with its
//! node count. Both are bounded when the tree is built, not only the nesting of
//! parentheses: `x1 + x1 + … + x1` with 10⁵ terms nests nothing but is a chain 10⁵ deep.
//! The limits are far above any signal a scenario describes (the paper's longest has
//! 20 nodes) and keep every pass within a few hundred kilobytes of stack.

/// Longest source text accepted, in bytes (checked before the text is tokenised).
pub const MAX_SOURCE_BYTES: usize = 100_000;

/// Most nodes a syntax tree may have (numbers, variables, operators and calls).
pub const MAX_NODES: usize = 10_000;

/// Longest path from the root of a tree to a leaf, in nodes. Each operator of a chain
/// such as `a + b + c` counts as one level.
pub const MAX_DEPTH: usize = 1_000;

/// Deepest nesting of parentheses and signs the parser follows (each level costs two
/// parser frames, which are larger than those of the later passes).
pub const MAX_NESTING: usize = 200;
