"""World models: the DINOv2 encoder, the JEPA-WM AdaLN and DINO-WM predictors, checkpoints."""
