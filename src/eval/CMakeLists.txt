# pgdvio_eval: sources are added here as the stage is built.
