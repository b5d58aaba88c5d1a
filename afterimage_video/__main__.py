from afterimage_video.cli.entry import command

command()
