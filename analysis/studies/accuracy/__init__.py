"""The accuracy study (inputs/studies/accuracy.yaml): its runs per scene, figures and report."""
