# pgdvio_state: sources are added here as the stage is built.
