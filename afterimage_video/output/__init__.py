"""The output stage: the timed sequence written as files, one folder a job.

timing/ (the timeline), codec/ (bitstream syntax), container/ (muxing), ffmpeg/ (running
it), writers/ (one module a file kind), pictures/ (sheets, chart, cards), export/ (the
orchestration: a request in, every file written or none).
"""
