"""jsPsych study folders: the stimuli, the vendored jsPsych, the plugin, and a timeline."""
