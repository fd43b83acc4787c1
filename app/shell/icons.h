// Font Awesome 4.7 code points used by the shell, as UTF-8 (the font ships in Debian's
// fonts-font-awesome; merged into the UI font by app/shell/style.cpp).
#pragma once

#define FURROW_ICON_MIN 0xf000
#define FURROW_ICON_MAX 0xf2e0
#define ICON_FOLDER_OPEN "\xef\x81\xbc"   // U+F07C
#define ICON_FOLDER "\xef\x81\xbb"        // U+F07B
#define ICON_FILE "\xef\x85\x9b"          // U+F15B
#define ICON_SAVE "\xef\x83\x87"          // U+F0C7
#define ICON_PICTURE "\xef\x80\xbe"       // U+F03E
#define ICON_CAMERA "\xef\x80\xb0"        // U+F030
#define ICON_VIDEO "\xef\x80\xbd"         // U+F03D
#define ICON_CLOUD "\xef\x83\x82"         // U+F0C2
#define ICON_CHECK "\xef\x80\x8c"         // U+F00C
#define ICON_TIMES "\xef\x80\x8d"         // U+F00D
#define ICON_WARNING "\xef\x81\xb1"       // U+F071
#define ICON_COGS "\xef\x82\x85"          // U+F085
#define ICON_TASKS "\xef\x82\xae"         // U+F0AE
#define ICON_LIST "\xef\x80\xba"          // U+F03A
#define ICON_CUBE "\xef\x86\xb2"          // U+F1B2
#define ICON_CROSSHAIRS "\xef\x81\x9b"    // U+F05B
#define ICON_LEAF "\xef\x81\xac"          // U+F06C
#define ICON_ROAD "\xef\x80\x98"          // U+F018
#define ICON_TABLE "\xef\x83\x8e"         // U+F0CE
#define ICON_BAR_CHART "\xef\x82\x80"     // U+F080
#define ICON_INFO "\xef\x84\xa9"          // U+F129
#define ICON_QUESTION "\xef\x84\xa8"      // U+F128
#define ICON_PLAY "\xef\x81\x8b"          // U+F04B
#define ICON_PAUSE "\xef\x81\x8c"         // U+F04C
#define ICON_STEP_FORWARD "\xef\x81\x91"  // U+F051
#define ICON_STEP_BACKWARD "\xef\x81\x88" // U+F048
#define ICON_TRASH "\xef\x87\xb8"         // U+F1F8
#define ICON_PENCIL "\xef\x81\x80"        // U+F040
#define ICON_EXTERNAL "\xef\x82\x8e"      // U+F08E
#define ICON_FLASK "\xef\x83\x83"         // U+F0C3
#define ICON_EXCHANGE "\xef\x83\xac"      // U+F0EC
#define ICON_BULLSEYE "\xef\x85\x80"      // U+F140
