# pgdvio_imu: sources are added here as the stage is built.
