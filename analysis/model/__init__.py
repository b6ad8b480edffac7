"""The physics set-up: Hertz closed forms, opt-in effects, and the ChainModel both engines take."""
