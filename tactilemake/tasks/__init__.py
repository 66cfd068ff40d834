"""The task layer: one module per stage, each declaring what it reads, makes and takes (see
:mod:`tactilemake.tasks.base`), and the I/O edge that calls the pure algorithm in
:mod:`tactilemake.stages`. Here spec fields meet stages: domain problems become spec lines."""
